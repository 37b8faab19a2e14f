// Copyright 2026 The pomcpe Authors.
//
// How the search values a leaf: the seam between the tree search
// (planner/tree_search.h) and what it knows of the world beyond the tree,
// as OpenSpiel's algorithms/mcts.h has its Evaluator.
//
// A simulation leaves the tree at a new node, or where the tree stops
// growing (its node limit, or the deepest level its stack holds); the value
// of the rest of the history from there is the leaf's value. An evaluator
// is a class with this shape:
//
//   struct Path;   the evaluator's state of one simulation in flight, one
//                  per search thread (LeafValue::kBeliefBound keeps the
//                  exact belief at each level of the path);
//   static constexpr bool kPriors;  whether PriorsAt can be true: with
//                  priors, a node's actions start, at its first selection,
//                  at the evaluator's value of each (as one visit) instead
//                  of being tried once each;
//   void SetRoot(absl::Span<const State> samples);  the root's particles
//                  changed (not during a search: the evaluator is read by
//                  every search thread at once);
//   void Follow(Path&, int depth, int action, int observation) const;
//                  the simulation went from `depth` down through (action,
//                  observation);
//   bool PriorsAt(const Path&, int depth) const;
//   double Prior(Path&, int depth, int action) const;
//   double Value(Path&, int depth, State s, uint64_t memory, double
//                gamma_pow, Rng&, int64_t& steps) const;
//                  the leaf at `depth` (gamma^depth = gamma_pow), where the
//                  simulation is in state s with the model's rollout memory;
//                  `steps` counts the model calls it makes.
//
// The search is a template over the evaluator (LeafEvaluator holds which
// one a tree uses, chosen once when the tree is made), so that the calls on
// the hot path, one per tree level, are direct and inline: a rollout's
// Follow is nothing at all. Adding an evaluator is adding a class and an
// alternative of LeafEvaluator. Internal to the planner.

#ifndef POMCPE_PLANNER_LEAF_EVALUATOR_H_
#define POMCPE_PLANNER_LEAF_EVALUATOR_H_

#include <cstdint>
#include <memory>
#include <variant>
#include <vector>

#include "absl/types/span.h"
#include "planner/belief_bound.h"
#include "planner/options.h"
#include "pomcpe/model.h"
#include "pomcpe/random.h"

namespace pomcpe {

// LeafValue::kRollout: random actions, or the model's rollout policy, from
// the leaf's state until the horizon (gamma^depth < epsilon, or max_depth).
class RolloutEvaluator final {
 public:
  struct Path {};
  static constexpr bool kPriors = false;

  // `options` resolved (gamma set); `model` outlives the evaluator.
  RolloutEvaluator(const Model& model, const PlannerOptions& options);

  void SetRoot(absl::Span<const State>) {}
  void Follow(Path&, int, int, int) const {}
  bool PriorsAt(const Path&, int) const { return false; }
  double Prior(Path&, int, int) const { return 0.0; }
  double Value(Path&, int depth, State s, uint64_t memory, double gamma_pow, Rng& rng,
               int64_t& steps) const {
    const int max_steps = Steps(depth, gamma_pow);
    if (max_steps == 0) return 0.0;
    const Model::RolloutReturn r = model_->Rollout(s, memory, max_steps, gamma_, rng);
    steps += r.steps;
    return r.value;
  }

 private:
  // How many steps a rollout from `depth` may take: while gamma^depth >=
  // epsilon and depth < max_depth. gamma_pow is the same product of gamma
  // at a depth on every path, so the counts are tabled once and CountSteps
  // runs the loop only for a gamma_pow the table lacks.
  int Steps(int depth, double gamma_pow) const {
    const size_t i = static_cast<size_t>(depth);
    if (i < steps_.size() && depth_gamma_pow_[i] == gamma_pow) return steps_[i];
    return CountSteps(depth, gamma_pow);
  }
  int CountSteps(int depth, double gamma_pow) const;

  const Model* model_;
  double gamma_;
  double epsilon_;
  int max_depth_;
  // Per depth up to kTableDepth: gamma^depth as the search multiplies it,
  // and the rollout steps left from there.
  static constexpr int kTableDepth = 4096;
  std::vector<double> depth_gamma_pow_;
  std::vector<int> steps_;
};

// LeafValue::kBeliefBound: the lower bound of planner/belief_bound.h at the
// exact belief of the leaf's history, which Follow filters along the path
// from the root's particles; the bound's one-step lookahead as each new
// node's priors. Where the filter cannot follow (the root holds a state the
// bound does not know, or an observation the exact belief rules out), a
// rollout.
class BeliefBoundEvaluator final {
 public:
  struct Path {
    std::vector<BeliefBound::Belief> at;  // level 0 unused: the root's is the evaluator's
    std::vector<char> known;
    BeliefBound::Scratch scratch;
  };
  static constexpr bool kPriors = true;

  BeliefBoundEvaluator(const Model& model, const PlannerOptions& options,
                       std::shared_ptr<const BeliefBound> bound);

  void SetRoot(absl::Span<const State> samples);
  void Follow(Path& path, int depth, int action, int observation) const {
    const size_t next = static_cast<size_t>(depth) + 1;
    if (path.at.size() <= next) {
      path.at.resize(next + 1);
      path.known.resize(next + 1, 0);
    }
    const BeliefBound::Belief* from = At(path, depth);
    path.known[next] =
        from != nullptr && bound_->Update(*from, action, observation, path.scratch, &path.at[next]);
  }
  bool PriorsAt(const Path& path, int depth) const { return At(path, depth) != nullptr; }
  // Only where PriorsAt.
  double Prior(Path& path, int depth, int action) const {
    return bound_->Lookahead(*At(path, depth), action, path.scratch);
  }
  double Value(Path& path, int depth, State s, uint64_t memory, double gamma_pow, Rng& rng,
               int64_t& steps) const {
    if (const BeliefBound::Belief* at = At(path, depth)) return bound_->Value(*at, path.scratch);
    RolloutEvaluator::Path none;
    return rollout_.Value(none, depth, s, memory, gamma_pow, rng, steps);
  }

 private:
  // The path's belief at `depth` (the root's at 0), or null where the
  // filter lost the path.
  const BeliefBound::Belief* At(const Path& path, int depth) const {
    if (depth == 0) return root_known_ ? &root_ : nullptr;
    return path.known[static_cast<size_t>(depth)] ? &path.at[static_cast<size_t>(depth)] : nullptr;
  }

  std::shared_ptr<const BeliefBound> bound_;
  RolloutEvaluator rollout_;
  // The belief the root's non-terminal samples weigh equally, and whether
  // each of them is a state the bound knows.
  BeliefBound::Belief root_;
  bool root_known_ = false;
  BeliefBound::Scratch root_scratch_;
};

// The evaluator of one tree, fixed when the tree is made.
using LeafEvaluator = std::variant<RolloutEvaluator, BeliefBoundEvaluator>;

// The bound's evaluator when `bound` is not null (options.leaf_value is then
// kBeliefBound), else rollouts.
LeafEvaluator MakeLeafEvaluator(const Model& model, const PlannerOptions& options,
                                std::shared_ptr<const BeliefBound> bound);

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_LEAF_EVALUATOR_H_
