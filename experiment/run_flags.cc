// Copyright 2026 The pomcpe Authors.

#include "experiment/run_flags.h"

#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "domains/plugins.h"
#include "planner/belief_bound_cache.h"

ABSL_FLAG(std::string, domain_plugins, "", pomcpe::kDomainPluginsHelp);
ABSL_FLAG(std::string, domain, "long_hallway",
          "long_hallway, tiger, rocksample, pomdp_file (with --params=path=FILE) or a "
          "domain of a --domain_plugins library");
ABSL_FLAG(std::string, params, "", "domain parameters, e.g. k1=1,k2=1,start=E or n=7,k=8");
ABSL_FLAG(std::string, algorithm, "pomcpe", "pomcp or pomcpe");
ABSL_FLAG(std::string, variant, "default",
          "POMCPe parameter set: default (measured best), thesis (the thesis's form "
          "exactly) or custom; the flags below override it");
ABSL_FLAG(std::optional<double>, c, std::nullopt,
          "UCB1 constant; default: the model's reward range");
ABSL_FLAG(std::optional<double>, e, std::nullopt,
          "entropy weight; default: the rule in docs/pomcpe.md");
ABSL_FLAG(std::optional<int>, k_threshold, std::nullopt,
          "particles in an action's children before its reduction is passed up");
ABSL_FLAG(std::optional<double>, entropy_discount, std::nullopt,
          "lambda in (0,1]: a reduction d levels below counts lambda^d");
ABSL_FLAG(std::optional<double>, entropy_gate, std::nullopt,
          "noise gate z on one-step reductions (0 = off)");
ABSL_FLAG(std::optional<std::string>, entropy_decay, std::nullopt,
          "decay of the entropy term: log, ucb or linear");
ABSL_FLAG(std::optional<bool>, entropy_gate_hard, std::nullopt,
          "apply the gate as a hard threshold instead of subtracting it");
ABSL_FLAG(std::optional<bool>, entropy_cap, std::nullopt,
          "cap the entropy term's DH + maxDH at the node's entropy H(b)");
ABSL_FLAG(std::optional<bool>, entropy_gamma_discount, std::nullopt,
          "also discount a reduction by gamma^d");
ABSL_FLAG(std::optional<std::string>, recommendation, std::nullopt, "q, visits, q_visited, visits_then_q or value_plus_information");
ABSL_FLAG(std::optional<double>, shaping, std::nullopt,
          "weight of potential-based entropy shaping (0 = off)");
ABSL_FLAG(std::optional<double>, k_observation, std::nullopt,
          "observation widening: a new observation child only while children <= k_observation "
          "* N^alpha_observation (default: 5 for vector observations, 0 = off otherwise)");
ABSL_FLAG(std::optional<double>, alpha_observation, std::nullopt,
          "observation widening's exponent, in [0, 1] (default 1/15 when widening)");
ABSL_FLAG(std::optional<std::string>, value_scale, std::nullopt,
          "what c and e are measured in: absolute (units of return) or tree_range (multiples "
          "of the spread of Q in the tree)");
// The help text below states the limit (a flag's help must be a literal).
static_assert(pomcpe::kAutomaticBoundMaxStates == 1000,
              "--leaf_value's help text states the automatic bound's state limit");
ABSL_FLAG(std::optional<std::string>, leaf_value, std::nullopt,
          "how a new leaf is valued: auto (the default: belief_bound where it is built for at "
          "most 1000 states and raises the start above a blind policy, else rollout), rollout "
          "(from the simulated state) or belief_bound (a point-based lower bound at the exact "
          "belief; enumerable models, discount < 1)");
ABSL_FLAG(int, particles, 1000, "root particles");
ABSL_FLAG(int, search_threads, 1,
          "threads per Plan (1: one tree, one thread)");
ABSL_FLAG(std::string, parallel_search, "root_trees",
          "how search_threads > 1 share a Plan: root_trees (independent trees, root statistics "
          "merged) or shared_tree (one tree, one lock, virtual loss)");
ABSL_FLAG(double, virtual_loss, 1.0,
          "shared_tree: a simulation in flight counts as a visit returning Q - virtual_loss * c");
ABSL_FLAG(int64_t, sims_per_step, 10000, "simulations per step (0: time only)");
ABSL_FLAG(double, time_per_step_ms, 0, "planning time per step in ms (0: simulations only)");
ABSL_FLAG(int, episodes, 100, "episodes per configuration");
ABSL_FLAG(int, max_steps, 200, "step limit per episode");
ABSL_FLAG(uint64_t, seed, 1, "run seed; episode i derives its seeds from it");

namespace pomcpe {

absl::StatusOr<ExperimentConfig> ExperimentConfigFromFlags() {
  ExperimentConfig base;
  base.domain = absl::GetFlag(FLAGS_domain);
  base.params = absl::GetFlag(FLAGS_params);
  base.episodes = absl::GetFlag(FLAGS_episodes);
  base.max_steps = absl::GetFlag(FLAGS_max_steps);
  base.sims_per_step = absl::GetFlag(FLAGS_sims_per_step);
  base.time_per_step = absl::Milliseconds(absl::GetFlag(FLAGS_time_per_step_ms));
  base.seed = absl::GetFlag(FLAGS_seed);
  base.planner.particles = absl::GetFlag(FLAGS_particles);
  base.planner.search_threads = absl::GetFlag(FLAGS_search_threads);
  absl::StatusOr<ParallelSearch> parallel = ParseParallelSearch(absl::GetFlag(FLAGS_parallel_search));
  if (!parallel.ok()) return parallel.status();
  base.planner.parallel_search = *parallel;
  base.planner.virtual_loss = absl::GetFlag(FLAGS_virtual_loss);

  // The variant first, then every flag given explicitly on top of it.
  std::vector<std::pair<std::string, std::string>> settings = {
      {"algorithm", absl::GetFlag(FLAGS_algorithm)}, {"variant", absl::GetFlag(FLAGS_variant)}};
  auto add_number = [&](const char* key, const std::optional<double>& v) {
    if (v) settings.emplace_back(key, absl::StrCat(*v));
  };
  if (auto v = absl::GetFlag(FLAGS_k_threshold)) settings.emplace_back("k_threshold", absl::StrCat(*v));
  add_number("c", absl::GetFlag(FLAGS_c));
  add_number("e", absl::GetFlag(FLAGS_e));
  add_number("entropy_discount", absl::GetFlag(FLAGS_entropy_discount));
  add_number("entropy_gate", absl::GetFlag(FLAGS_entropy_gate));
  add_number("shaping", absl::GetFlag(FLAGS_shaping));
  add_number("k_observation", absl::GetFlag(FLAGS_k_observation));
  add_number("alpha_observation", absl::GetFlag(FLAGS_alpha_observation));
  if (auto v = absl::GetFlag(FLAGS_entropy_decay)) settings.emplace_back("entropy_decay", *v);
  if (auto v = absl::GetFlag(FLAGS_recommendation)) settings.emplace_back("recommendation", *v);
  if (auto v = absl::GetFlag(FLAGS_value_scale)) settings.emplace_back("value_scale", *v);
  if (auto v = absl::GetFlag(FLAGS_leaf_value)) settings.emplace_back("leaf_value", *v);
  if (auto v = absl::GetFlag(FLAGS_entropy_gate_hard)) {
    settings.emplace_back("entropy_gate_hard", *v ? "true" : "false");
  }
  if (auto v = absl::GetFlag(FLAGS_entropy_cap)) {
    settings.emplace_back("entropy_cap", *v ? "true" : "false");
  }
  if (auto v = absl::GetFlag(FLAGS_entropy_gamma_discount)) {
    settings.emplace_back("entropy_gamma_discount", *v ? "true" : "false");
  }
  for (const auto& [key, value] : settings) {
    if (absl::Status s = SetOption(key, value, &base); !s.ok()) return s;
  }

  return base;
}

}  // namespace pomcpe
