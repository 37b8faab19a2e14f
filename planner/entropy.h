// Copyright 2026 The pomcpe Authors.
//
// Entropy of a particle multiset, H = -sum_s p(s) log p(s) (natural log), with
// p(s) = c(s) / n, and its O(1) update when one particle is added.
//
// Pokharel's Proposition 1: adding a particle to a state that had c particles
// out of n gives
//
//   H_{n+1} = n H_n / (n+1)
//             - [c (log(c+1) - log c) + log(c+1) + n log n - (n+1) log(n+1)] / (n+1).
//
// As written it subtracts nearly equal logarithms of large numbers, and drifts
// on skewed sets (relative error 1.8e-6 after 10^7 additions with one rare
// particle). The same identity rearranged with log1p,
//
//   H_{n+1} = [n H_n - c log1p(1/c) + n log1p(1/n) + log1p((n-c)/(c+1))] / (n+1),
//
// computes each term without cancellation, and for a one-state set (c = n)
// the first two terms are the same expression, so H stays exactly 0.

#ifndef POMCPE_PLANNER_ENTROPY_H_
#define POMCPE_PLANNER_ENTROPY_H_

#include <cmath>
#include <cstdint>

namespace pomcpe {

// x log1p(1/x), taken as 0 at x = 0 (its limit).
inline double XLog1pInv(double x) { return x > 0 ? x * std::log1p(1.0 / x) : 0.0; }

// The update's logarithms of small counts, tabulated: the update runs once
// per tree step of every POMCPe simulation, and three calls into libm were
// most of what POMCPe's bookkeeping cost over POMCP's (bench/planner_bench.cc).
struct EntropyTables {
  static constexpr int64_t kSize = 4096;
  double xlog1p_inv[kSize];  // XLog1pInv(k), computed by that function
  double log[kSize];         // log(k); log[0] unused
  double inverse[kSize];     // 1 / k; inverse[0] unused
  EntropyTables();
};
extern const EntropyTables kEntropyTables;

inline double XLog1pInvOfCount(int64_t k) {
  return k < EntropyTables::kSize ? kEntropyTables.xlog1p_inv[k]
                                  : XLog1pInv(static_cast<double>(k));
}

inline double InverseOfCount(int64_t k) {
  return k < EntropyTables::kSize ? kEntropyTables.inverse[k] : 1.0 / static_cast<double>(k);
}

// Entropy after adding one particle to a state holding `c` of the `n`
// particles of a set whose entropy was `h` (c = 0 for a new state). For
// counts in the tables, log1p((n - c) / (c + 1)) is taken as
// log(n + 1) - log(c + 1): each logarithm is correctly rounded, so the
// difference is within a few ulps of log(4096) (~1e-15) of the exact value,
// and it is exactly 0 when c = n.
inline double EntropyAfterAdd(double h, int64_t n, int64_t c) {
  const double dn = static_cast<double>(n), dc = static_cast<double>(c);
  const double ratio_log = n + 1 < EntropyTables::kSize
                               ? kEntropyTables.log[n + 1] - kEntropyTables.log[c + 1]
                               : std::log1p((dn - dc) / (dc + 1.0));
  const double sum = dn * h - XLog1pInvOfCount(c) + XLog1pInvOfCount(n) + ratio_log;
  const double next =
      n + 1 < EntropyTables::kSize ? sum * kEntropyTables.inverse[n + 1] : sum / (dn + 1.0);
  return next > 0 ? next : 0.0;
}

// Proposition 1 exactly as the thesis writes it; kept for the numerics test
// that shows why EntropyAfterAdd is used instead.
inline double ThesisEntropyAfterAdd(double h, int64_t n, int64_t c) {
  const double dn = static_cast<double>(n), dc = static_cast<double>(c);
  const double clogc = c > 0 ? dc * (std::log(dc + 1) - std::log(dc)) : 0.0;
  const double nlogn = n > 0 ? dn * std::log(dn) : 0.0;
  return (-1.0 / (dn + 1)) * (clogc + std::log(dc + 1) + nlogn - (dn + 1) * std::log(dn + 1)) +
         h * dn / (dn + 1);
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_ENTROPY_H_
