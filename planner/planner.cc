// Copyright 2026 The pomcpe Authors.

#include "planner/planner.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "planner/belief_bound_cache.h"
#include "planner/root_parallel.h"
#include "planner/shared_tree.h"
#include "planner/tree_search.h"

namespace pomcpe {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view rule, double got) {
  return absl::InvalidArgumentError(
      absl::StrCat("planner option ", field, " must be ", rule, ", got ", got));
}

// Weights past this would overflow the sums the search forms with them
// (c times a square root above 1 is inf at 1e308). Models' rewards are
// within +-kMaxReward (checked), so a default c (the reward range) is
// within it, and a return of at most 10^5 steps of them is finite.
constexpr double kMaxWeight = 1e102;
constexpr double kMaxReward = 1e100;

bool Weight(double w) { return w >= 0 && w <= kMaxWeight; }

absl::Status Validate(const Model& model, const PlannerOptions& o) {
  // First: c's and e's defaults are made from the range.
  const double low = model.min_reward(), high = model.max_reward();
  if (!(low >= -kMaxReward && high <= kMaxReward && low <= high)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "model's reward range [", low, ", ", high, "] must be ordered and within +-1e100"));
  }
  if (!Weight(o.c)) return Invalid("c", "in [0, 1e102]", o.c);
  // NaN: resolved after the leaf value, on which e's default depends.
  if (!std::isnan(o.e) && !Weight(o.e)) return Invalid("e", "in [0, 1e102]", o.e);
  if (o.k_threshold < 0) return Invalid("k_threshold", ">= 0", o.k_threshold);
  if (!(o.entropy_discount > 0 && o.entropy_discount <= 1)) {
    return Invalid("entropy_discount", "in (0, 1]", o.entropy_discount);
  }
  if (!Weight(o.entropy_gate)) return Invalid("entropy_gate", "in [0, 1e102]", o.entropy_gate);
  if (!Weight(o.shaping)) return Invalid("shaping", "in [0, 1e102]", o.shaping);
  if (o.particles < 1 || o.particles > 10'000'000) {
    return Invalid("particles", "in [1, 10^7]", o.particles);
  }
  if (o.min_particles < 0 || o.min_particles > 10'000'000) {
    return Invalid("min_particles", "in [0, 10^7] (or -1: particles)", o.min_particles);
  }
  if (o.topup_tries_per_particle < 1) {
    return Invalid("topup_tries_per_particle", ">= 1", o.topup_tries_per_particle);
  }
  if (!(o.gamma > 0 && o.gamma <= 1)) return Invalid("gamma", "in (0, 1]", o.gamma);
  if (!(o.epsilon > 0 && o.epsilon < 1)) return Invalid("epsilon", "in (0, 1)", o.epsilon);
  if (o.max_depth < 1 || o.max_depth > 100'000) {
    return Invalid("max_depth", "in [1, 100000]", o.max_depth);
  }
  if (o.max_nodes < 0) return Invalid("max_nodes", ">= 0", static_cast<double>(o.max_nodes));
  if (o.search_threads < 1 || o.search_threads > kMaxSearchThreads) {
    return Invalid("search_threads", absl::StrCat("in [1, ", kMaxSearchThreads, "]"),
                   o.search_threads);
  }
  if (!Weight(o.virtual_loss)) return Invalid("virtual_loss", "in [0, 1e102]", o.virtual_loss);
  if (model.num_actions() < 1 || model.num_observations() < 1) {
    return absl::InvalidArgumentError("model has no actions or no observations");
  }
  return absl::OkStatus();
}

}  // namespace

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
  PlannerOptions o = options;
  if (std::isnan(o.c)) o.c = DefaultExploration(*model, o.value_scale);
  if (std::isnan(o.gamma)) o.gamma = model->discount();
  if (o.min_particles == -1) o.min_particles = o.particles;
  if (absl::Status s = Validate(*model, o); !s.ok()) return s;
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
    o.e = o.algorithm == Algorithm::kPomcpe ? DefaultEntropyWeight(*model, o.value_scale, o.leaf_value)
                                            : 0;
  }
  if (o.recommendation == Recommendation::kAuto) {
    o.recommendation = DefaultRecommendation(o.algorithm, o.leaf_value);
  }
  if (o.search_threads > 1 && o.parallel_search == ParallelSearch::kSharedTree) {
    // planner/shared_tree.cc: one tree, search_threads generators.
    std::unique_ptr<Planner> planner(new Planner(model, o, bound));
    planner->shared_ = std::make_unique<SharedTreeSearch>(*planner->first_, o.search_threads);
    return planner;
  }
  // Root parallelisation (planner/root_parallel.cc): search_threads
  // independent trees, each with its own particles and generator and a share
  // of the node limit.
  const int trees = o.search_threads;
  if (trees > 1 && o.max_nodes > 0) o.max_nodes = (o.max_nodes + trees - 1) / trees;
  std::unique_ptr<Planner> planner(new Planner(model, o, bound));
  if (trees > 1) {
    planner->root_parallel_ =
        std::make_unique<RootParallelSearch>(*planner->first_, model, o, trees);
  }
  return planner;
}

Planner::Planner(std::shared_ptr<const Model> model, const PlannerOptions& options,
                 std::shared_ptr<const BeliefBound> bound)
    : model_(model),
      options_(options),
      first_(std::make_unique<TreeSearch>(model, options, std::move(bound))) {}

Planner::~Planner() = default;

absl::StatusOr<PlanResult> Planner::Plan(const Budget& budget) {
  if (first_->terminal()) {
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
  if (root_parallel_ != nullptr) return root_parallel_->Plan(budget);
  if (shared_ != nullptr) return shared_->Plan(budget);
  return first_->Plan(budget);
}

absl::StatusOr<PendingAdvance> Planner::PrepareAdvance(int action, int observation) const {
  return first_->PrepareAdvance(action, observation);
}

void Planner::CommitAdvance(PendingAdvance pending) {
  if (root_parallel_ != nullptr) {
    root_parallel_->Advance(std::move(pending));
  } else {
    first_->Commit(std::move(pending));
  }
}

absl::Status Planner::Advance(int action, int observation) {
  absl::StatusOr<PendingAdvance> pending = PrepareAdvance(action, observation);
  if (!pending.ok()) return pending.status();
  CommitAdvance(*std::move(pending));
  return absl::OkStatus();
}

PlanResult Planner::Statistics() const {
  PlanResult result = first_->Statistics();
  if (root_parallel_ != nullptr) result = root_parallel_->Statistics(result);
  return result;
}

BeliefSummary Planner::Belief(int top_k) const { return first_->Belief(top_k); }

Planner::TreeView Planner::Tree(const TreeQuery& query) const { return first_->Tree(query); }

bool Planner::terminal() const { return first_->terminal(); }

int64_t Planner::node_count() const {
  int64_t nodes = first_->tree().belief_count();
  if (root_parallel_ != nullptr) nodes += root_parallel_->node_count();
  return nodes;
}

int64_t Planner::action_node_count() const { return first_->tree().action_count(); }

int64_t Planner::root_visits() const { return first_->root().visits; }

Planner::MemoryReport Planner::Memory() const {
  MemoryReport r = first_->Memory();
  if (root_parallel_ != nullptr) root_parallel_->AddMemory(&r);
  return r;
}

size_t Planner::MemoryBytes() const {
  const MemoryReport r = Memory();
  return r.node_storage_bytes + r.particle_heap_bytes + r.root_sample_bytes;
}

const ParticleCounts& Planner::TEST_root_particles() const { return first_->root().particles; }

double Planner::TEST_ValueSpread() const { return first_->TEST_ValueSpread(); }

std::vector<Planner::ChildView> Planner::TEST_RootChildren(int action) const {
  return first_->TEST_RootChildren(action);
}

double Planner::TEST_RootReductionByDefinition(int action) const {
  return first_->TEST_RootReductionByDefinition(action);
}

}  // namespace pomcpe
