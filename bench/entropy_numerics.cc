// Copyright 2026 The pomcpe Authors.
//
// pomcpe-entropy-numerics: the error of the O(1) entropy update on skewed
// particle sets, for the planner's own path (ParticleCounts keeping n H and
// adding F(n) - F(c) per particle, planner/entropy.h) beside Proposition 1
// as the thesis writes it. The numbers are quoted in docs/pomcpe.md.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>

#include "planner/entropy.h"
#include "planner/particle_counts.h"

int main() {
  using pomcpe::ParticleCounts;
  using pomcpe::ThesisEntropyAfterAdd;
  for (int64_t n : {int64_t{1000000}, int64_t{10000000}}) {
    // One particle of one state, then n of another.
    ParticleCounts ours;
    ours.Add(1, /*track_entropy=*/true);
    double thesis = ThesisEntropyAfterAdd(0, 0, 0);
    for (int64_t i = 0; i < n; ++i) {
      ours.Add(2, /*track_entropy=*/true);
      thesis = ThesisEntropyAfterAdd(thesis, i + 1, i);
    }
    const double dn = static_cast<double>(n), total = dn + 1;
    const double exact = (dn / total) * std::log1p(1.0 / dn) + std::log(total) / total;
    std::printf("1 rare + %9lld: relative error n H form %.2e, thesis form %.2e\n",
                static_cast<long long>(n), std::fabs(ours.entropy() - exact) / exact,
                std::fabs(thesis - exact) / exact);
  }
  ParticleCounts ours;
  double thesis = 0;
  for (int64_t i = 0; i < 10000000; ++i) {
    ours.Add(7, /*track_entropy=*/true);
    thesis = ThesisEntropyAfterAdd(thesis, i, i);
  }
  std::printf("one state x 10^7: H n H form %g, thesis form %g (exact 0)\n", ours.entropy(),
              thesis);
  return 0;
}
