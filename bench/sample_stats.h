// Copyright 2026 The pomcpe Authors.
//
// Order statistics of a sample, for the measuring tools (pomcpe-bench,
// pomcpe-load, pomcpe-soak), so that every p50 and p99 they print means the
// same thing.

#ifndef POMCPE_BENCH_SAMPLE_STATS_H_
#define POMCPE_BENCH_SAMPLE_STATS_H_

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pomcpe {

// The sample value of rank round(p (n - 1)) in sorted order, p in [0, 1]:
// p = 0 is the minimum, 1 the maximum, and every result is a value that
// occurred (no interpolation). 0 for an empty sample.
inline double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  return v[std::min(static_cast<size_t>(rank + 0.5), v.size() - 1)];
}

// The median: the middle value, or the mean of the two middle values. 0 for
// an empty sample.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace pomcpe

#endif  // POMCPE_BENCH_SAMPLE_STATS_H_
