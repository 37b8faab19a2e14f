// Copyright 2026 The pomcpe Authors.
//
// The order statistics every measuring tool reports (bench/sample_stats.h).

#include "bench/sample_stats.h"

#include <vector>

#include "gtest/gtest.h"

namespace pomcpe {
namespace {

TEST(SampleStats, PercentileIsTheValueOfRoundedRankAndNeverInterpolates) {
  const std::vector<double> v = {5, 1, 4, 2, 3};  // sorted: 1 2 3 4 5
  EXPECT_EQ(Percentile(v, 0.0), 1);
  EXPECT_EQ(Percentile(v, 0.5), 3);
  EXPECT_EQ(Percentile(v, 0.99), 5);  // rank 3.96 rounds to 4
  EXPECT_EQ(Percentile(v, 1.0), 5);
  EXPECT_EQ(Percentile(v, 0.3), 2);  // rank 1.2
  EXPECT_EQ(Percentile(v, 2.0), 5);  // clamped
  EXPECT_EQ(Percentile({}, 0.5), 0);
  // p99 of 100 values 1..100: rank 98.01, the 99th value.
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);
  EXPECT_EQ(Percentile(hundred, 0.99), 99);
}

TEST(SampleStats, MedianAveragesTheTwoMiddleValuesOfAnEvenSample) {
  EXPECT_EQ(Median({3, 1, 2}), 2);
  EXPECT_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(Median({}), 0);
}

}  // namespace
}  // namespace pomcpe
