// Copyright 2026 The pomcpe Authors.

#include "planner/planner.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "planner/belief_bound_cache.h"
#include "planner/search.h"
#include "planner/tree_search.h"
#include "port/model_fault.h"

namespace pomcpe {

double DefaultExploration(const Model& model, ValueScale scale) {
  return scale == ValueScale::kTreeRange ? 1.0 : model.max_reward() - model.min_reward();
}

double DefaultEntropyWeight(const Model& model, ValueScale scale, LeafValue leaf) {
  // The bound's leaves and priors value information already (what a belief
  // that knows more can earn); a bonus on top only pulls the search from
  // the actions they rank first.
  if (leaf == LeafValue::kBeliefBound) return 0;
  return scale == ValueScale::kTreeRange ? 0.25 : (model.max_reward() - model.min_reward()) / 4;
}

Recommendation DefaultRecommendation(Algorithm algorithm, LeafValue leaf) {
  // With a rollout's noisy leaves the visit counts are the steadier
  // estimate of which action is best; with the bound's leaves and priors Q
  // is exact where the tree has converged, and the visits are spread by an
  // exploration constant sized for rollouts' noise.
  return algorithm == Algorithm::kPomcpe && leaf == LeafValue::kRollout ? Recommendation::kVisits
                                                                         : Recommendation::kQ;
}

absl::StatusOr<std::unique_ptr<Planner>> Planner::Create(
    std::shared_ptr<const Model> model, const PlannerOptions& options,
    const std::function<absl::Status()>& interrupted) {
  if (model == nullptr) return absl::InvalidArgumentError("no model");
  try {
    return CreateForModel(std::move(model), options, interrupted);
  } catch (...) {
    return CaughtModelFault("making the planner (its initial belief, or its leaves' bound)");
  }
}

absl::StatusOr<std::unique_ptr<Planner>> Planner::CreateForModel(
    std::shared_ptr<const Model> model, const PlannerOptions& options,
    const std::function<absl::Status()>& interrupted) {
  PlannerOptions o = options;
  if (std::isnan(o.c)) o.c = DefaultExploration(*model, o.value_scale);
  if (std::isnan(o.gamma)) o.gamma = model->discount();
  if (o.min_particles == -1) o.min_particles = o.particles;
  const bool vector_observations = model->observation_dimensions() > 0;
  if (std::isnan(o.k_observation)) {
    o.k_observation = vector_observations ? kDefaultObservationWidening : 0.0;
  }
  if (std::isnan(o.alpha_observation)) {
    o.alpha_observation = WidensObservations(o) ? kDefaultObservationWideningExponent : 0.0;
  }
  // The belief bound needs indexed observations to filter by; a widened
  // tree values its leaves by rollouts.
  if (WidensObservations(o) && o.leaf_value == LeafValue::kAuto) o.leaf_value = LeafValue::kRollout;
  if (absl::Status s = ValidatePlannerOptions(*model, o); !s.ok()) return s;
  std::shared_ptr<const BeliefBound> bound;
  if (o.leaf_value == LeafValue::kAuto || o.leaf_value == LeafValue::kBeliefBound) {
    const bool automatic = o.leaf_value == LeafValue::kAuto;
    absl::StatusOr<std::shared_ptr<const BeliefBound>> found =
        automatic ? AutomaticBeliefBound(model, o.gamma, interrupted)
                  : SharedBeliefBound(model, o.gamma, interrupted);
    if (!found.ok()) {
      return absl::Status(found.status().code(),
                          absl::StrCat("planner option leaf_value ",
                                       LeafValueName(o.leaf_value), ": ",
                                       found.status().message()));
    }
    bound = *std::move(found);
    // auto's choice, so that options() says what was taken.
    o.leaf_value = bound != nullptr ? LeafValue::kBeliefBound : LeafValue::kRollout;
  }
  // After the leaf value: e's default and the recommendation depend on it.
  if (std::isnan(o.e)) {
    o.e = o.algorithm == Algorithm::kPomcpe && !WidensObservations(o)
              ? DefaultEntropyWeight(*model, o.value_scale, o.leaf_value)
              : 0;
  }
  if (o.recommendation == Recommendation::kAuto) {
    o.recommendation = DefaultRecommendation(o.algorithm, o.leaf_value);
  }
  // Root parallelisation shares the node limit out among its trees; a
  // shared tree is one tree with all of it.
  if (o.search_threads > 1 && o.parallel_search == ParallelSearch::kRootTrees && o.max_nodes > 0) {
    o.max_nodes = (o.max_nodes + o.search_threads - 1) / o.search_threads;
  }
  std::unique_ptr<Search> search = MakeSearch(model, o, bound);
  return std::unique_ptr<Planner>(new Planner(std::move(model), o, std::move(search)));
}

Planner::Planner(std::shared_ptr<const Model> model, const PlannerOptions& options,
                 std::unique_ptr<Search> search)
    : model_(std::move(model)), options_(options), search_(std::move(search)) {}

Planner::~Planner() = default;

absl::StatusOr<PlanResult> Planner::Plan(const Budget& budget) {
  if (search_->terminal()) {
    return absl::FailedPreconditionError("the episode has ended: every particle is terminal");
  }
  if (budget.simulations < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("budget simulations must be >= 0, got ", budget.simulations));
  }
  if (budget.time < absl::ZeroDuration()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "budget time must be >= 0, got ", absl::FormatDuration(budget.time)));
  }
  if (budget.simulations == 0 && budget.time == absl::ZeroDuration() &&
      budget.deadline == absl::InfiniteFuture() && budget.cancel == nullptr &&
      !budget.should_stop) {
    return absl::InvalidArgumentError(
        "budget needs a positive simulation count, a time or a deadline");
  }
  try {
    return search_->Plan(budget);
  } catch (...) {
    const absl::Status fault = CaughtModelFault(
        "a search", "the search tree was dropped (the belief and the step are as they were)");
    // The search stopped part-way: visits counted without their returns,
    // particles without their visits. The root's belief is as it was (a
    // search adds particles below the root only), so only the tree goes.
    search_->DropTrees();
    return fault;
  }
}

absl::StatusOr<PendingAdvance> Planner::PrepareAdvance(int action,
                                                       const Observation& observation) const {
  try {
    return search_->PrepareAdvance(action, observation);
  } catch (...) {
    return CaughtModelFault("preparing the real step");
  }
}

void Planner::CommitAdvance(PendingAdvance pending) { search_->CommitAdvance(std::move(pending)); }

absl::Status Planner::Advance(int action, const Observation& observation) {
  absl::StatusOr<PendingAdvance> pending = PrepareAdvance(action, observation);
  if (!pending.ok()) return pending.status();
  CommitAdvance(*std::move(pending));
  return absl::OkStatus();
}

PlanResult Planner::Statistics() const { return search_->Statistics(); }

BeliefSummary Planner::Belief(int top_k) const { return search_->Belief(top_k); }

TreeView Planner::Tree(const TreeQuery& query) const { return search_->Tree(query); }

bool Planner::terminal() const { return search_->terminal(); }

int64_t Planner::node_count() const { return search_->node_count(); }

int64_t Planner::root_visits() const { return search_->root_visits(); }

MemoryReport Planner::Memory() const { return search_->Memory(); }

const ParticleCounts& Planner::TEST_root_particles() const {
  return search_->first().root().particles;
}

double Planner::TEST_ValueSpread() const { return search_->first().TEST_ValueSpread(); }

std::vector<RootChild> Planner::TEST_RootChildren(int action) const {
  return search_->first().TEST_RootChildren(action);
}

double Planner::TEST_RootReductionByDefinition(int action) const {
  return search_->first().TEST_RootReductionByDefinition(action);
}

}  // namespace pomcpe
