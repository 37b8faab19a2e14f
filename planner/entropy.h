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
// particle). Multiplied through by n + 1 it says that n H, which is
// n log n - sum_s c(s) log c(s), grows by
//
//   F(n) - F(c),   F(k) = (k+1) log(k+1) - k log k = log(k+1) + k log1p(1/k),
//
// whose terms are positive and free of cancellation, so a set keeps n H
// (ParticleCounts::nh) and adds one difference per particle: no division,
// one table value per count, and exactly 0 for a one-state set (c = n).

#ifndef POMCPE_PLANNER_ENTROPY_H_
#define POMCPE_PLANNER_ENTROPY_H_

#include <cmath>
#include <cstdint>

namespace pomcpe {

// x log1p(1/x), taken as 0 at x = 0 (its limit).
inline double XLog1pInv(double x) { return x > 0 ? x * std::log1p(1.0 / x) : 0.0; }

// x log1p(1/x) for x >= 4096, from its series
// 1 - 1/(2x) + 1/(3x^2) - 1/(4x^3) + 1/(5x^4) - ...: the first omitted term
// is below 2e-19, far under an ulp of the result (~1), so this is as exact as
// libm's log1p and costs no logarithm. Nodes near the root hold more than
// 4 096 particles, and their updates were a libm call or two each.
inline double XLog1pInvLarge(double x) {
  const double t = 1.0 / x;
  return 1.0 - t * (0.5 - t * (1.0 / 3.0 - t * (0.25 - t * 0.2)));
}

// (k + 1) log(k + 1) - k log k, the change in sum_s c(s) log c(s) when a
// state's count goes from k to k + 1, written as log(k + 1) + k log1p(1/k)
// (two positive terms: no cancellation).
inline double CountTermFromLibm(double k) { return std::log(k + 1.0) + XLog1pInv(k); }

// Tables of small counts: the update runs once per tree step of every
// POMCPe simulation. One 8-byte value per count: the profile showed the
// update's time in cache misses on its tables (five, then one of 32-byte
// rows, 128 KiB), and 32 KiB of them mostly stays in the cache.
struct EntropyTables {
  static constexpr int64_t kSize = 4096;
  double count_term[kSize];  // CountTermFromLibm(k)
  double inverse[kSize];     // 1 / k; inverse[0] = 0 (nothing to divide)
  EntropyTables();
};
extern const EntropyTables kEntropyTables;

inline double CountTerm(int64_t k) {
  if (k < EntropyTables::kSize) return kEntropyTables.count_term[k];
  const double x = static_cast<double>(k);
  return std::log(x + 1.0) + XLog1pInvLarge(x);
}

inline double InverseOfCount(int64_t k) {
  return k < EntropyTables::kSize ? kEntropyTables.inverse[k] : 1.0 / static_cast<double>(k);
}

// How much n H grows when one particle is added to a state holding `c` of the
// `n` particles (c = 0 for a new state). With n H = n log n - sum_s c(s) log c(s)
// the change is CountTerm(n) - CountTerm(c): Proposition 1 multiplied
// through by n + 1, with no division and one table value per count. It is
// exactly 0 when c = n (a one-state set stays at H = 0). Each term is within
// an ulp or two of the exact value (~2e-15 absolute for counts below 10^6),
// which n H, the sum of these terms, does not notice.
inline double NhIncrease(int64_t n, int64_t c) { return CountTerm(n) - CountTerm(c); }

// Entropy after adding one particle to a state holding `c` of the `n`
// particles of a set whose entropy was `h`: the update in terms of H, for
// tests and benchmarks (the planner keeps n H and calls NhIncrease).
inline double EntropyAfterAdd(double h, int64_t n, int64_t c) {
  const double next = (static_cast<double>(n) * h + NhIncrease(n, c)) /
                      (static_cast<double>(n) + 1.0);
  return next > 0 ? next : 0.0;
}

// Proposition 1 exactly as the thesis writes it; kept for the numerics test
// that shows why the n H form is used instead.
inline double ThesisEntropyAfterAdd(double h, int64_t n, int64_t c) {
  const double dn = static_cast<double>(n), dc = static_cast<double>(c);
  const double clogc = c > 0 ? dc * (std::log(dc + 1) - std::log(dc)) : 0.0;
  const double nlogn = n > 0 ? dn * std::log(dn) : 0.0;
  return (-1.0 / (dn + 1)) * (clogc + std::log(dc + 1) + nlogn - (dn + 1) * std::log(dn + 1)) +
         h * dn / (dn + 1);
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_ENTROPY_H_
