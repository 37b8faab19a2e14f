// Copyright 2026 The pomcpe Authors.
//
// One belief bound per (model, discount) for as long as the model lives.
//
// Why: the bound depends on nothing but the model's tables and the
// discount, and takes from milliseconds to seconds to build (RockSample(7,8)
// about ten). Every episode of an experiment and every session of a model
// in a server would otherwise build the same one again.
//
// A model is known by its shared_ptr's ownership (its control block), not
// its address, so a new model allocated where a freed one was is never
// taken for it. An entry whose model is gone is dropped on the next lookup;
// the bound it held is freed once no planner holds it.

#ifndef POMCPE_PLANNER_BELIEF_BOUND_CACHE_H_
#define POMCPE_PLANNER_BELIEF_BOUND_CACHE_H_

#include <functional>
#include <memory>

#include "absl/status/statusor.h"
#include "planner/belief_bound.h"
#include "pomcpe/model.h"

namespace pomcpe {

// The bound of `model` at discount `gamma`, built with the default limits on
// the first call (`interrupted` as in BeliefBound::Build) and shared after
// it. A failed build is not remembered: the next call tries again (an
// interrupted build may succeed with more time). Thread-safe; two callers
// that miss at once may both build, and the first to finish is kept.
absl::StatusOr<std::shared_ptr<const BeliefBound>> SharedBeliefBound(
    const std::shared_ptr<const Model>& model, double gamma,
    const std::function<absl::Status()>& interrupted = nullptr);

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_BELIEF_BOUND_CACHE_H_
