// Copyright 2026 The pomcpe Authors.
//
// The O(1) entropy update against the definition.

#include "planner/entropy.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pomcpe/random.h"
#include "gtest/gtest.h"
#include "planner/particle_counts.h"

namespace pomcpe {
namespace {

double EntropyOf(const std::vector<int64_t>& counts) {
  double n = 0;
  for (int64_t c : counts) n += static_cast<double>(c);
  double h = 0;
  for (int64_t c : counts) {
    if (c > 0) h -= (c / n) * std::log(c / n);
  }
  return h;
}

TEST(EntropyUpdate, IncrementalEqualsRecomputationOverLongRandomInsertions) {
  for (int states : {2, 7, 50, 1000}) {
    Rng rng(states);
    ParticleCounts counts;
    std::vector<int64_t> reference(states, 0);
    for (int i = 1; i <= 200000; ++i) {
      // Skewed draws: low state numbers far more likely.
      const int s = static_cast<int>(rng.Uniform(1 + rng.Uniform(states)));
      counts.Add(s, /*track_entropy=*/true);
      ++reference[s];
      if (i % 997 == 0 || i < 50) {
        const double exact = EntropyOf(reference);
        ASSERT_NEAR(counts.entropy(), exact, 1e-9 * std::max(exact, 1e-3))
            << "states=" << states << " after " << i << " insertions";
      }
    }
    EXPECT_NEAR(counts.entropy(), counts.ComputeEntropy(), 1e-9 * counts.ComputeEntropy());
  }
}

TEST(EntropyUpdate, OneStateSetStaysExactlyZero) {
  ParticleCounts counts;
  for (int i = 0; i < 100000; ++i) counts.Add(42, true);
  EXPECT_EQ(counts.entropy(), 0.0);
}

TEST(EntropyUpdate, SkewedSetWithOneRareParticleStaysAccurate) {
  // One rare particle, then 10^6 copies of another state: the thesis's form
  // drifts here, the log1p form must not.
  ParticleCounts counts;
  double thesis = 0;
  counts.Add(1, true);
  thesis = ThesisEntropyAfterAdd(thesis, 0, 0);
  const int64_t n = 1000000;
  for (int64_t i = 0; i < n; ++i) {
    thesis = ThesisEntropyAfterAdd(thesis, i + 1, i);
    counts.Add(2, true);
  }
  const double total = static_cast<double>(n + 1);
  // H = (n/N) log(N/n) + (1/N) log N, written so that it loses no digits.
  const double exact = (static_cast<double>(n) / total) * std::log1p(1.0 / static_cast<double>(n)) +
                       std::log(total) / total;
  EXPECT_NEAR(counts.entropy(), exact, 1e-12 * exact);
  // Not a requirement, a record of why the rearranged form is used.
  EXPECT_GT(std::abs(thesis - exact), std::abs(counts.entropy() - exact));
}

TEST(EntropyUpdate, TabulatedCountsAgreeWithLibmOnBothSidesOfTheTable) {
  // Every (n, c) near the table's edge and a spread below it: the tabulated
  // update must match the log1p form to within 1e-14 relative.
  auto reference = [](double h, int64_t n, int64_t c) {
    const double dn = static_cast<double>(n), dc = static_cast<double>(c);
    return (dn * h - XLog1pInv(dc) + XLog1pInv(dn) + std::log1p((dn - dc) / (dc + 1.0))) /
           (dn + 1.0);
  };
  const int64_t edge = EntropyTables::kSize;
  for (int64_t n : {int64_t{1}, int64_t{2}, int64_t{17}, int64_t{1000}, edge - 2, edge - 1, edge,
                    edge + 1, int64_t{100000}, int64_t{123456789}}) {
    for (int64_t c : {int64_t{0}, int64_t{1}, edge - 2, edge - 1, edge, n / 2, n - 1, n}) {
      if (c > n) continue;
      const double h = 0.3;
      const double want = reference(h, n, c);
      EXPECT_NEAR(EntropyAfterAdd(h, n, c), want, 1e-14 * std::max(1.0, want))
          << "n=" << n << " c=" << c;
    }
  }
}

TEST(EntropyUpdate, SeriesBeyondTheTableMatchesLibm) {
  for (double x : {4096.0, 4097.0, 5000.0, 65535.0, 1e6, 123456789.0, 1e12}) {
    const double want = x * std::log1p(1.0 / x);
    EXPECT_NEAR(XLog1pInvLarge(x), want, 4e-16) << "x=" << x;
  }
  for (int64_t k : {EntropyTables::kSize - 1, EntropyTables::kSize, int64_t{1} << 20}) {
    const double want = CountTermFromLibm(static_cast<double>(k));
    EXPECT_NEAR(CountTerm(k), want, 1e-15 * want) << "k=" << k;
  }
}

TEST(EntropyUpdate, ThesisFormulaReproducesItsOwnBaseCases) {
  // Appendix of the thesis: H_1 = 0; H_2 = 0 for a repeated particle and
  // log 2 for a new one.
  EXPECT_NEAR(ThesisEntropyAfterAdd(0, 0, 0), 0, 1e-15);
  EXPECT_NEAR(ThesisEntropyAfterAdd(0, 1, 1), 0, 1e-15);
  EXPECT_NEAR(ThesisEntropyAfterAdd(0, 1, 0), std::log(2.0), 1e-15);
  EXPECT_NEAR(EntropyAfterAdd(0, 1, 0), std::log(2.0), 1e-15);
  EXPECT_EQ(EntropyAfterAdd(0, 1, 1), 0.0);
}

TEST(ParticleCounts, CountsAndInsertionOrderSurviveTheSwitchToHashing) {
  ParticleCounts counts;
  for (int round = 0; round < 3; ++round) {
    for (State s = 100; s < 200; ++s) counts.Add(s * 7919, false);
  }
  ASSERT_EQ(counts.distinct(), 100);
  EXPECT_EQ(counts.total(), 300);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(counts.entries()[i].state, static_cast<State>(100 + i) * 7919);
    EXPECT_EQ(counts.entries()[i].count, 3);
  }
  EXPECT_NEAR(counts.ComputeEntropy(), std::log(100.0), 1e-12);
}

}  // namespace
}  // namespace pomcpe
