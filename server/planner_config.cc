// Copyright 2026 The pomcpe Authors.

#include "server/planner_config.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace pomcpe {

absl::StatusOr<PlannerOptions> OptionsFromConfig(const v1::PlannerConfig& config,
                                                 int max_particles) {
  PlannerOptions o;
  switch (config.algorithm()) {
    case v1::POMCP:
      o.algorithm = Algorithm::kPomcp;
      break;
    case v1::POMCPE:
    case v1::ALGORITHM_UNSPECIFIED:
      o.algorithm = Algorithm::kPomcpe;
      break;
    default:
      return absl::InvalidArgumentError("planner.algorithm must be POMCP or POMCPE");
  }
  if (!config.variant().empty()) {
    if (absl::Status s = ApplyVariant(config.variant(), &o); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("planner.variant: ", s.message()));
    }
  }
  for (const auto& [name, has, value] :
       {std::tuple{"c", config.has_c(), config.c()}, std::tuple{"e", config.has_e(), config.e()},
        std::tuple{"entropy_discount", config.has_entropy_discount(), config.entropy_discount()},
        std::tuple{"entropy_gate", config.has_entropy_gate(), config.entropy_gate()},
        std::tuple{"epsilon", config.has_epsilon(), config.epsilon()},
        std::tuple{"shaping", config.has_shaping(), config.shaping()},
        std::tuple{"virtual_loss", config.has_virtual_loss(), config.virtual_loss()},
        std::tuple{"k_observation", config.has_k_observation(), config.k_observation()},
        std::tuple{"alpha_observation", config.has_alpha_observation(),
                   config.alpha_observation()}}) {
    if (has && !std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrCat("planner.", name, " must be finite"));
    }
  }
  if (config.has_c()) o.c = config.c();
  if (config.has_e()) o.e = config.e();
  if (config.has_k_threshold()) o.k_threshold = config.k_threshold();
  if (config.has_entropy_discount()) o.entropy_discount = config.entropy_discount();
  if (config.has_entropy_gate()) o.entropy_gate = config.entropy_gate();
  if (config.has_entropy_gate_hard()) o.entropy_gate_hard = config.entropy_gate_hard();
  if (config.has_entropy_cap()) o.entropy_cap = config.entropy_cap();
  if (config.has_entropy_gamma_discount()) {
    o.entropy_gamma_discount = config.entropy_gamma_discount();
  }
  if (config.has_shaping()) o.shaping = config.shaping();
  if (config.has_k_observation()) o.k_observation = config.k_observation();
  if (config.has_alpha_observation()) o.alpha_observation = config.alpha_observation();
  if (config.has_epsilon()) o.epsilon = config.epsilon();
  if (config.has_max_depth()) o.max_depth = config.max_depth();
  if (!config.entropy_decay().empty()) {
    absl::StatusOr<EntropyDecay> decay = ParseEntropyDecay(config.entropy_decay());
    if (!decay.ok()) return absl::InvalidArgumentError(absl::StrCat("planner.", decay.status().message()));
    o.entropy_decay = *decay;
  }
  if (!config.recommendation().empty()) {
    absl::StatusOr<Recommendation> r = ParseRecommendation(config.recommendation());
    if (!r.ok()) return absl::InvalidArgumentError(absl::StrCat("planner.", r.status().message()));
    o.recommendation = *r;
  }
  if (config.particles() != 0) {
    if (config.particles() < 1 || config.particles() > max_particles) {
      return absl::InvalidArgumentError(absl::StrCat(
          "planner.particles must be in [1, ", max_particles, "], got ", config.particles()));
    }
    o.particles = config.particles();
  }
  o.seed = config.seed() == 0 ? 1 : config.seed();
  if (config.search_threads() != 0) o.search_threads = config.search_threads();
  if (!config.parallel_search().empty()) {
    absl::StatusOr<ParallelSearch> p = ParseParallelSearch(config.parallel_search());
    if (!p.ok()) return absl::InvalidArgumentError(absl::StrCat("planner.", p.status().message()));
    o.parallel_search = *p;
  }
  if (config.has_virtual_loss()) o.virtual_loss = config.virtual_loss();
  if (!config.value_scale().empty()) {
    absl::StatusOr<ValueScale> v = ParseValueScale(config.value_scale());
    if (!v.ok()) return absl::InvalidArgumentError(absl::StrCat("planner.", v.status().message()));
    o.value_scale = *v;
  }
  if (!config.leaf_value().empty()) {
    absl::StatusOr<LeafValue> v = ParseLeafValue(config.leaf_value());
    if (!v.ok()) return absl::InvalidArgumentError(absl::StrCat("planner.", v.status().message()));
    o.leaf_value = *v;
  }
  return o;
}

v1::PlannerConfig ConfigFromOptions(const PlannerOptions& o, const std::string& variant) {
  v1::PlannerConfig out;
  const bool pomcp = o.algorithm == Algorithm::kPomcp;
  out.set_algorithm(pomcp ? v1::POMCP : v1::POMCPE);
  out.set_variant(pomcp ? "" : variant.empty() ? "default" : variant);
  if (!std::isnan(o.c)) out.set_c(o.c);
  if (!std::isnan(o.e)) out.set_e(o.e);
  out.set_k_threshold(o.k_threshold);
  out.set_entropy_discount(o.entropy_discount);
  out.set_entropy_gate(o.entropy_gate);
  out.set_entropy_gate_hard(o.entropy_gate_hard);
  out.set_entropy_cap(o.entropy_cap);
  out.set_entropy_gamma_discount(o.entropy_gamma_discount);
  out.set_entropy_decay(EntropyDecayName(o.entropy_decay));
  out.set_recommendation(RecommendationName(o.recommendation));
  out.set_shaping(o.shaping);
  if (!std::isnan(o.k_observation)) out.set_k_observation(o.k_observation);
  if (!std::isnan(o.alpha_observation)) out.set_alpha_observation(o.alpha_observation);
  out.set_particles(o.particles);
  if (!std::isnan(o.epsilon)) out.set_epsilon(o.epsilon);
  out.set_max_depth(o.max_depth);
  out.set_seed(o.seed);
  out.set_search_threads(o.search_threads);
  out.set_parallel_search(ParallelSearchName(o.parallel_search));
  out.set_virtual_loss(o.virtual_loss);
  out.set_value_scale(ValueScaleName(o.value_scale));
  out.set_leaf_value(LeafValueName(o.leaf_value));
  return out;
}

}  // namespace pomcpe
