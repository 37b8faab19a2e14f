// Copyright 2026 The pomcpe Authors.

#include "planner/options.h"

#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "port/quote.h"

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

}  // namespace

absl::Status ValidatePlannerOptions(const Model& model, const PlannerOptions& o) {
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
  if (o.particles < 1 || o.particles > kMaxParticles) {
    return Invalid("particles", "in [1, 10^7]", o.particles);
  }
  if (o.min_particles < 0 || o.min_particles > kMaxParticles) {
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
  const bool vector_observations = model.observation_dimensions() > 0;
  if (model.num_actions() < 1 || (!vector_observations && model.num_observations() < 1)) {
    return absl::InvalidArgumentError("model has no actions or no observations");
  }
  if (!Weight(o.k_observation)) return Invalid("k_observation", "in [0, 1e102]", o.k_observation);
  if (!(o.alpha_observation >= 0 && o.alpha_observation <= 1)) {
    return Invalid("alpha_observation", "in [0, 1]", o.alpha_observation);
  }
  if (!WidensObservations(o)) {
    if (vector_observations) {
      return absl::InvalidArgumentError(
          "planner option k_observation must be > 0 for a model with vector observations "
          "(observation widening is how the search meets an observation twice)");
    }
    return absl::OkStatus();
  }
  if (!model.has_observation_probability()) {
    return absl::InvalidArgumentError(
        "planner option k_observation > 0 (observation widening) needs the model's "
        "observation likelihood, which this model does not give");
  }
  if (o.search_threads > 1 && o.parallel_search == ParallelSearch::kSharedTree) {
    return absl::InvalidArgumentError(
        "observation widening (k_observation > 0) runs one tree per thread: use "
        "parallel_search root_trees");
  }
  if (o.leaf_value == LeafValue::kBeliefBound) {
    return absl::InvalidArgumentError(
        "observation widening (k_observation > 0) values leaves by rollouts, not leaf_value "
        "belief_bound");
  }
  if (o.algorithm == Algorithm::kPomcpe && !std::isnan(o.e) && o.e > 0) {
    return absl::InvalidArgumentError(
        "planner option e must be 0 with observation widening (k_observation > 0): POMCPe's "
        "entropy term is not yet defined on a belief of weighted particles");
  }
  return absl::OkStatus();
}

absl::Status ApplyVariant(absl::string_view variant, PlannerOptions* o) {
  if (variant == "thesis") {
    o->k_threshold = 10;
    o->entropy_decay = EntropyDecay::kLog;
    o->entropy_gate = 0;
    o->entropy_gate_hard = false;
    o->entropy_cap = false;
    o->entropy_discount = 1.0;
    o->entropy_gamma_discount = false;
    o->recommendation = Recommendation::kQ;
    o->shaping = 0;
    o->leaf_value = LeafValue::kRollout;
    return absl::OkStatus();
  }
  if (variant == "default") {
    // PlannerOptions' field defaults are the default variant.
    const PlannerOptions defaults;
    o->k_threshold = defaults.k_threshold;
    o->entropy_decay = defaults.entropy_decay;
    o->entropy_gate = defaults.entropy_gate;
    o->entropy_gate_hard = defaults.entropy_gate_hard;
    o->entropy_cap = defaults.entropy_cap;
    o->entropy_discount = defaults.entropy_discount;
    o->entropy_gamma_discount = defaults.entropy_gamma_discount;
    o->recommendation = defaults.recommendation;
    o->shaping = defaults.shaping;
    o->leaf_value = defaults.leaf_value;
    return absl::OkStatus();
  }
  if (variant == "custom") return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "unknown variant ", Quote(variant), "; allowed: default, thesis, custom"));
}

namespace {

constexpr std::pair<EntropyDecay, const char*> kDecays[] = {
    {EntropyDecay::kLog, "log"}, {EntropyDecay::kUcb, "ucb"}, {EntropyDecay::kLinear, "linear"}};
constexpr std::pair<Recommendation, const char*> kRecommendations[] = {
    {Recommendation::kAuto, "auto"},
    {Recommendation::kQ, "q"},
    {Recommendation::kVisits, "visits"},
    {Recommendation::kQVisited, "q_visited"},
    {Recommendation::kVisitsThenQ, "visits_then_q"},
    {Recommendation::kValuePlusInformation, "value_plus_information"}};
constexpr std::pair<ValueScale, const char*> kValueScales[] = {
    {ValueScale::kAbsolute, "absolute"}, {ValueScale::kTreeRange, "tree_range"}};
constexpr std::pair<LeafValue, const char*> kLeafValues[] = {
    {LeafValue::kAuto, "auto"},
    {LeafValue::kRollout, "rollout"},
    {LeafValue::kBeliefBound, "belief_bound"}};
constexpr std::pair<ParallelSearch, const char*> kParallelSearches[] = {
    {ParallelSearch::kRootTrees, "root_trees"}, {ParallelSearch::kSharedTree, "shared_tree"}};

template <typename Enum, size_t N>
const char* NameOf(const std::pair<Enum, const char*> (&table)[N], Enum value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return "?";
}

template <typename Enum, size_t N>
absl::StatusOr<Enum> Parse(const std::pair<Enum, const char*> (&table)[N],
                           absl::string_view what, absl::string_view name) {
  std::string allowed;
  for (const auto& [v, n] : table) {
    if (n == name) return v;
    absl::StrAppend(&allowed, allowed.empty() ? "" : ", ", n);
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown ", what, " ", Quote(name), "; allowed: ", allowed));
}

}  // namespace

const char* EntropyDecayName(EntropyDecay decay) { return NameOf(kDecays, decay); }
absl::StatusOr<EntropyDecay> ParseEntropyDecay(absl::string_view name) {
  return Parse(kDecays, "entropy_decay", name);
}
const char* RecommendationName(Recommendation r) { return NameOf(kRecommendations, r); }
absl::StatusOr<Recommendation> ParseRecommendation(absl::string_view name) {
  return Parse(kRecommendations, "recommendation", name);
}
const char* ValueScaleName(ValueScale v) { return NameOf(kValueScales, v); }
absl::StatusOr<ValueScale> ParseValueScale(absl::string_view name) {
  return Parse(kValueScales, "value_scale", name);
}
const char* LeafValueName(LeafValue v) { return NameOf(kLeafValues, v); }
absl::StatusOr<LeafValue> ParseLeafValue(absl::string_view name) {
  return Parse(kLeafValues, "leaf_value", name);
}
const char* ParallelSearchName(ParallelSearch p) { return NameOf(kParallelSearches, p); }
absl::StatusOr<ParallelSearch> ParseParallelSearch(absl::string_view name) {
  return Parse(kParallelSearches, "parallel_search", name);
}

}  // namespace pomcpe
