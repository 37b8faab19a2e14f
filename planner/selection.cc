// Copyright 2026 The pomcpe Authors.

#include "planner/selection.h"

#include <algorithm>
#include <cmath>

namespace pomcpe {

ActionSelection::ActionSelection(const PlannerOptions& options)
    : options_(options), entropy_(TracksEntropy(options)) {
  switch (options_.entropy_decay) {
    case EntropyDecay::kUcb:
      decay_table_ = kVisitTables.inv_sqrt;
      break;
    case EntropyDecay::kLinear:
      decay_table_ = kEntropyTables.inverse;  // 1 / n, and 0 at n = 0
      break;
    default:
      decay_table_ = kVisitTables.inv_sqrt_log1p;
  }
}

double ActionSelection::EntropyDecayAt(int64_t visits) const {
  if (visits < VisitTables::kSize) return decay_table_[visits];
  const double n = static_cast<double>(visits);
  switch (options_.entropy_decay) {
    case EntropyDecay::kUcb:
      return 1.0 / std::sqrt(n);
    case EntropyDecay::kLinear:
      return 1.0 / n;
    default:
      return 1.0 / std::sqrt(std::log(n + 1.0));
  }
}

int ActionSelection::Recommend(const std::vector<ActionStats>& stats,
                               double root_entropy) const {
  int64_t min_visits = 1;
  if (options_.recommendation == Recommendation::kQVisited) {
    for (const ActionStats& a : stats) min_visits = std::max(min_visits, (a.visits + 1) / 2);
  }
  const bool by_visits =
      options_.recommendation == Recommendation::kVisits ||
      (options_.recommendation == Recommendation::kVisitsThenQ && root_entropy > 0);
  // For POMCP dh and max_dh are 0, so value plus information is Q.
  auto information = [&](const ActionStats& x) {
    return x.q + options_.e * Information(x.dh, x.max_dh, root_entropy);
  };
  int best = -1;
  for (int i = 0; i < static_cast<int>(stats.size()); ++i) {
    const ActionStats& a = stats[i];
    if (a.visits < min_visits) continue;
    if (best < 0) {
      best = i;
      continue;
    }
    const ActionStats& incumbent = stats[best];
    bool better;
    if (options_.recommendation == Recommendation::kValuePlusInformation) {
      better = entropy_ ? information(a) > information(incumbent) : a.q > incumbent.q;
    } else if (by_visits) {
      better = a.visits > incumbent.visits ||
               (a.visits == incumbent.visits && a.q > incumbent.q);
    } else {
      better = a.q > incumbent.q || (a.q == incumbent.q && a.visits > incumbent.visits);
    }
    if (better) best = i;
  }
  return best;
}

}  // namespace pomcpe
