// Copyright 2026 The pomcpe Authors.
//
// One belief bound per (model, discount) for as long as the model lives.
//
// Why: the bound depends on nothing but the model's tables and the
// discount, and its build grows with the states and the backups' work
// (BeliefBound::Limits: up to about a second of backups, and the tables of
// a model of many states before them). Every episode of an experiment and
// every session of a model in a server would otherwise build the same one
// again.
//
// A model is known by its shared_ptr's ownership (its control block), not
// its address, so a new model allocated where a freed one was is never
// taken for it. An entry whose model is gone is dropped on the next lookup;
// the bound it held is freed once no planner holds it.

#ifndef POMCPE_PLANNER_BELIEF_BOUND_CACHE_H_
#define POMCPE_PLANNER_BELIEF_BOUND_CACHE_H_

#include <cstdint>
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

// LeafValue::kAuto's choice: the shared bound of `model` at `gamma` where it
// is worth reading at the leaves, else null (rollouts). Worth it when
//  - the model lists its distributions, gamma is in (0, 1) and the model
//    has at most kAutomaticBoundMaxStates states: the search filters the
//    exact belief along every simulation and reads every vector at each
//    new node, a cost that grows with the states (RockSample(7,8), 12 544
//    states: about 25 times a rollout's); the models measured with it
//    (docs/decisions/0013 and 0015) have up to 870 (tagavoid), where it
//    still beats rollouts at a simulation budget and at a time budget;
//  - the build succeeds (a refusal means rollouts; an interruption is
//    returned, as the caller's deadline has passed);
//  - the backups raised the bound at the start above the best blind
//    policy's value there (by more than 1e-6 of the range of discounted
//    returns): otherwise the leaves would carry nothing a rollout does not.
inline constexpr int64_t kAutomaticBoundMaxStates = 1000;
absl::StatusOr<std::shared_ptr<const BeliefBound>> AutomaticBeliefBound(
    const std::shared_ptr<const Model>& model, double gamma,
    const std::function<absl::Status()>& interrupted = nullptr);

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_BELIEF_BOUND_CACHE_H_
