// Copyright 2026 The pomcpe Authors.
//
// The domains pomcpe-bench's search benchmarks run on, and the planner
// settings they share: 1 000 root particles, seed 1, 10 000 simulations a
// search.

#ifndef POMCPE_BENCH_BENCH_DOMAINS_H_
#define POMCPE_BENCH_BENCH_DOMAINS_H_

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "domains/registry.h"
#include "planner/options.h"
#include "pomcpe/model.h"

namespace pomcpe {
namespace bench {

inline constexpr int64_t kSimulations = 10'000;

struct Domain {
  const char* label;
  const char* name;
  const char* params;
};

// Random rollouts everywhere: RockSample's is the setting of Silver &
// Veness's speed figures and the one the speed target is stated in, and
// Tiger's keeps the figures comparable across its change of default
// rollout (docs/decisions/0012).
inline const std::vector<Domain>& Domains() {
  static const auto* domains = new std::vector<Domain>{
      {"tiger", "tiger", "rollout=random"},
      {"rocksample_7_8", "rocksample", "n=7,k=8,rollout=random"},
      {"rocksample_11_11", "rocksample", "n=11,k=11,rollout=random"},
      {"long_hallway_1_1", "long_hallway", "k1=1,k2=1"},
      {"long_hallway_2_2", "long_hallway", "k1=2,k2=2"},
      {"hallway_pomdp", "pomdp_file", "path=" POMCPE_MODELS_DIR "/hallway.pomdp"},
  };
  return *domains;
}

// The domain's model, or null when it does not load.
inline std::shared_ptr<const Model> Load(const Domain& d) {
  absl::StatusOr<std::unique_ptr<Model>> model = MakeModel(d.name, d.params);
  if (!model.ok()) return nullptr;
  return std::shared_ptr<const Model>(*std::move(model));
}

inline PlannerOptions Options(Algorithm algorithm) {
  PlannerOptions o;
  o.algorithm = algorithm;
  // The search with rollouts, whose speed the tables of docs/performance.md
  // follow across changes; the default (auto) takes the belief bound on
  // the small domains, a different search.
  o.leaf_value = LeafValue::kRollout;
  o.particles = 1000;
  o.seed = 1;
  return o;
}

}  // namespace bench
}  // namespace pomcpe

#endif  // POMCPE_BENCH_BENCH_DOMAINS_H_
