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

// x log1p(1/x) for x >= 4096, from its series
// 1 - 1/(2x) + 1/(3x^2) - 1/(4x^3) + 1/(5x^4) - ...: the first omitted term
// is below 2e-19, far under an ulp of the result (~1), so this is as exact as
// libm's log1p and costs no logarithm. Nodes near the root hold more than
// 4 096 particles, and their updates were a libm call or two each.
inline double XLog1pInvLarge(double x) {
  const double t = 1.0 / x;
  return 1.0 - t * (0.5 - t * (1.0 / 3.0 - t * (0.25 - t * 0.2)));
}

// The update's functions of small counts, tabulated: the update runs once
// per tree step of every POMCPe simulation, and libm's logarithms were most
// of what POMCPe's bookkeeping cost over POMCP's (bench/planner_bench.cc).
// One row per count k holds what an update reads for k (as n or as c), so an
// update reads two rows, not five scattered entries.
struct EntropyTables {
  static constexpr int64_t kSize = 4096;
  struct alignas(32) Row {
    double xlog1p_inv;    // XLog1pInv(k), computed by that function
    double log_next;      // log(k + 1)
    double inverse_next;  // 1 / (k + 1)
    double unused;        // rows of 32 bytes do not straddle cache lines
  };
  Row rows[kSize];
  double inverse[kSize];  // 1 / k; inverse[0] = 0 (nothing to divide)
  EntropyTables();
};
extern const EntropyTables kEntropyTables;

inline double XLog1pInvOfCount(int64_t k) {
  return k < EntropyTables::kSize ? kEntropyTables.rows[k].xlog1p_inv
                                  : XLog1pInvLarge(static_cast<double>(k));
}

inline double InverseOfCount(int64_t k) {
  return k < EntropyTables::kSize ? kEntropyTables.inverse[k] : 1.0 / static_cast<double>(k);
}

// Entropy after adding one particle to a state holding `c` of the `n`
// particles of a set whose entropy was `h` (c = 0 for a new state).
// log1p((n - c) / (c + 1)) is taken as log(n + 1) - log(c + 1) when c is in
// the tables (n too, or by one libm log): each logarithm is correctly
// rounded, so the difference is within a few ulps of log(n + 1) (~1e-15
// absolute) of the exact value, which the sum, of order n H, does not
// notice; and it is exactly 0 when c = n.
inline double EntropyAfterAdd(double h, int64_t n, int64_t c) {
  const double dn = static_cast<double>(n), dc = static_cast<double>(c);
  double next;
  if (n < EntropyTables::kSize) {  // and so c <= n is too
    const EntropyTables::Row& rn = kEntropyTables.rows[n];
    const EntropyTables::Row& rc = kEntropyTables.rows[c];
    next = (dn * h - rc.xlog1p_inv + rn.xlog1p_inv + (rn.log_next - rc.log_next)) *
           rn.inverse_next;
  } else {
    double x_c, ratio_log;
    if (c < EntropyTables::kSize) {
      x_c = kEntropyTables.rows[c].xlog1p_inv;
      ratio_log = std::log(dn + 1.0) - kEntropyTables.rows[c].log_next;
    } else {
      x_c = XLog1pInvLarge(dc);
      ratio_log = std::log1p((dn - dc) / (dc + 1.0));
    }
    next = (dn * h - x_c + XLog1pInvLarge(dn) + ratio_log) / (dn + 1.0);
  }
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
