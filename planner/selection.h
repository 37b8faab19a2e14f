// Copyright 2026 The pomcpe Authors.
//
// The two choices a search makes from its statistics (planner/planner.h has
// the formulas and their references):
//
//   Select     the action a simulation tries next at a belief node b:
//              argmax_a Q(b,a) + c sqrt(log N(b) / N(b,a))
//                              + e min(DH(b,a) + maxDH(b,a), H(b)) decay(N(b,a)),
//              untried actions first, ties broken uniformly at random;
//   Recommend  the action to execute at the root, by
//              PlannerOptions::recommendation.
//
// decay is 1 / sqrt(log(n + 1)) (the default), sqrt(log N(b) / n) (ucb) or
// 1 / n (linear); the min with H(b) is PlannerOptions::entropy_cap (on by
// default). DH passes through the noise gate here exactly as
// TreeSearch::Reduction computes it, with the gate's per-node part hoisted
// out of the loop over actions. Internal to the planner; Select is inline
// because it runs at every tree level of every simulation.

#ifndef POMCPE_PLANNER_SELECTION_H_
#define POMCPE_PLANNER_SELECTION_H_

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "planner/entropy.h"
#include "planner/options.h"
#include "planner/results.h"
#include "planner/search_tree.h"
#include "planner/visit_tables.h"
#include "pomcpe/model.h"

namespace pomcpe {

class ActionSelection {
 public:
  // `options` are resolved (no NaN left) and outlive nothing: they are
  // copied.
  explicit ActionSelection(const PlannerOptions& options);

  // The action to try at belief node `b` of `tree`, whose entropy is `h`
  // (unused by POMCP); c and e are multiplied by `scale` (1, or the tree's
  // spread of Q on ValueScale::kTreeRange); `rng` breaks ties.
  int Select(const SearchTree& tree, int32_t b, double h, double scale, Rng& rng) const;

  // The action to execute from root statistics `stats` (one tree's, or
  // several trees' merged); `root_entropy` decides visits_then_q and caps
  // value_plus_information's information. -1 when no action was visited.
  int Recommend(const std::vector<ActionStats>& stats, double root_entropy) const;

  // The entropy term's decay at `visits` visits, without the UCB form's
  // sqrt(log N(b)) (the caller's).
  double EntropyDecayAt(int64_t visits) const;

  // The information the entropy term weighs for an action of a node whose
  // entropy is `h`: DH + maxDH, at most h with PlannerOptions::entropy_cap.
  double Information(double dh, double max_dh, double h) const {
    const double information = dh + max_dh;
    return options_.entropy_cap ? std::min(information, h) : information;
  }

 private:
  PlannerOptions options_;
  bool entropy_;
  // EntropyDecayAt's values below VisitTables::kSize, for the chosen form
  // (looked up once, not switched on at every visit).
  const double* decay_table_;
};

inline int ActionSelection::Select(const SearchTree& tree, int32_t b, double h, double scale,
                                   Rng& rng) const {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const SearchTree::BeliefNode& node = tree.belief(b);
  const double sqrt_log_n = SqrtLog(std::max<int64_t>(node.visits, 1));
  double c = options_.c, e = options_.e;
  if (options_.value_scale == ValueScale::kTreeRange) {
    c *= scale;
    e *= scale;
  }
  const double exploration = c * sqrt_log_n;
  // The UCB form of the entropy decay is sqrt(log N(b) / N(b,a)).
  const double entropy_scale =
      e * (options_.entropy_decay == EntropyDecay::kUcb ? sqrt_log_n : 1.0);
  // The gate, hoisted: n_a DH counts above `threshold`, less `subtract` (the
  // gate's margin, or nothing).
  double threshold = -kInfinity, subtract = 0.0;
  if (options_.entropy_gate > 0) {
    threshold = options_.entropy_gate * static_cast<double>(node.particles.distinct() - 1) / 2.0;
    subtract = options_.entropy_gate_hard ? 0.0 : threshold;
  }
  const int num_actions = tree.num_actions();
  const SearchTree::ActionNode* actions = &tree.action(node.first_action);
  const SearchTree::ActionEntropy* entropy =
      entropy_ ? &tree.entropy_of(node.first_action) : nullptr;
  double best = -kInfinity;
  int choice = 0;
  uint32_t ties = 0;
  for (int i = 0; i < num_actions; ++i) {
    const SearchTree::ActionNode& a = actions[i];
    double score;
    if (a.visits == 0) {
      score = kInfinity;
    } else {
      score = a.q + exploration * a.explore;
      if (entropy != nullptr) {
        const SearchTree::ActionEntropy& x = entropy[i];
        const int64_t n = SearchTree::ChildParticles(a);
        const double n_dh = static_cast<double>(n) * h - x.sum_nh;
        const double dh = n_dh > threshold ? (n_dh - subtract) * InverseOfCount(n) : 0.0;
        const double decay =
            a.visits < kVisitTableSize ? decay_table_[a.visits] : EntropyDecayAt(a.visits);
        score += entropy_scale * Information(dh, x.max_dh, h) * decay;
      }
    }
    if (score > best) {
      best = score;
      choice = i;
      ties = 1;
    } else if (score == best && rng.Uniform(++ties) == 0) {
      choice = i;
    }
  }
  return choice;
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_SELECTION_H_
