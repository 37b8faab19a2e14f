// Copyright 2026 The pomcpe Authors.

#include "planner/leaf_evaluator.h"

#include <algorithm>
#include <utility>

namespace pomcpe {

RolloutEvaluator::RolloutEvaluator(const Model& model, const PlannerOptions& options)
    : model_(&model),
      gamma_(options.gamma),
      epsilon_(options.epsilon),
      max_depth_(options.max_depth) {
  const int levels = std::min(max_depth_, kTableDepth);
  depth_gamma_pow_.resize(static_cast<size_t>(levels) + 1);
  steps_.assign(static_cast<size_t>(levels) + 1, 0);
  double gamma_pow = 1.0;
  for (int d = 0; d <= levels; ++d) {
    depth_gamma_pow_[static_cast<size_t>(d)] = gamma_pow;
    gamma_pow *= gamma_;
  }
  // From depth d a rollout goes on at d + 1 with gamma_pow * gamma, the next
  // entry, so each count is one more than the next one's; the last is
  // counted by the loop itself.
  steps_[static_cast<size_t>(levels)] =
      CountSteps(levels, depth_gamma_pow_[static_cast<size_t>(levels)]);
  for (int d = levels - 1; d >= 0; --d) {
    const size_t i = static_cast<size_t>(d);
    if (depth_gamma_pow_[i] >= epsilon_) steps_[i] = 1 + steps_[i + 1];
  }
}

int RolloutEvaluator::CountSteps(int depth, double gamma_pow) const {
  int steps = 0;
  while (gamma_pow >= epsilon_ && depth < max_depth_) {
    gamma_pow *= gamma_;
    ++depth;
    ++steps;
  }
  return steps;
}

BeliefBoundEvaluator::BeliefBoundEvaluator(const Model& model, const PlannerOptions& options,
                                           std::shared_ptr<const BeliefBound> bound)
    : bound_(std::move(bound)), rollout_(model, options) {}

void BeliefBoundEvaluator::SetRoot(absl::Span<const State> samples) {
  root_known_ = bound_->FromSamples(samples, root_scratch_, &root_);
}

LeafEvaluator MakeLeafEvaluator(const Model& model, const PlannerOptions& options,
                                std::shared_ptr<const BeliefBound> bound) {
  if (bound != nullptr) {
    return LeafEvaluator(std::in_place_type<BeliefBoundEvaluator>, model, options,
                         std::move(bound));
  }
  return LeafEvaluator(std::in_place_type<RolloutEvaluator>, model, options);
}

}  // namespace pomcpe
