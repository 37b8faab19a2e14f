// Copyright 2026 The pomcpe Authors.

#include "planner/options.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "port/quote.h"

namespace pomcpe {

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
