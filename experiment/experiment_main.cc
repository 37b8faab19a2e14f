// Copyright 2026 The pomcpe Authors.
//
// pomcpe-experiment: plays whole episodes in-process and prints a summary
// table, or with --json one JSON object per configuration. --grid runs every
// combination of the listed values and prints the rows best first (by mean
// discounted return).

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "experiment/runner.h"

ABSL_FLAG(std::string, domain, "long_hallway", "long_hallway, tiger or rocksample");
ABSL_FLAG(std::string, params, "", "domain parameters, e.g. k1=1,k2=1,start=E or n=7,k=8");
ABSL_FLAG(std::string, algorithm, "pomcpe", "pomcp or pomcpe");
ABSL_FLAG(std::string, variant, "default",
          "POMCPe parameter set: default (measured best), thesis (SPEC section 1 "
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
ABSL_FLAG(std::optional<bool>, entropy_gamma_discount, std::nullopt,
          "also discount a reduction by gamma^d");
ABSL_FLAG(std::optional<std::string>, recommendation, std::nullopt, "q, visits, q_visited, visits_then_q or value_plus_information");
ABSL_FLAG(std::optional<double>, shaping, std::nullopt,
          "weight of potential-based entropy shaping (0 = off)");
ABSL_FLAG(int, particles, 1000, "root particles");
ABSL_FLAG(int64_t, sims_per_step, 10000, "simulations per step (0: time only)");
ABSL_FLAG(double, time_per_step_ms, 0, "planning time per step in ms (0: simulations only)");
ABSL_FLAG(int, episodes, 100, "episodes per configuration");
ABSL_FLAG(int, max_steps, 200, "step limit per episode");
ABSL_FLAG(uint64_t, seed, 1, "run seed; episode i derives its seeds from it");
ABSL_FLAG(int, threads, 2, "episodes played in parallel");
ABSL_FLAG(bool, json, false, "print JSON (one object per line) instead of a table");
ABSL_FLAG(std::optional<int>, trace, std::nullopt,
          "play only episode N (0-based, same seeds as in a full run) and print every step");
ABSL_FLAG(std::string, grid, "",
          "grid search, e.g. 'c=10,20,50;e=0,100,500': every combination, best first");

namespace {

int Fail(const absl::Status& status) {
  std::cerr << "pomcpe-experiment: " << status << "\n";
  return 2;
}

void ShowProgress(const std::string& label, int done, int total) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r%s [%s] %d/%d", label.c_str(), bar.c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "plays POMCP / POMCPe episodes in-process.\n"
      "  pomcpe-experiment --domain=long_hallway --params=k1=1,k2=1 --episodes=100\n"
      "  pomcpe-experiment --grid='c=20,50,100;e=100,500' --json");
  std::vector<char*> rest = absl::ParseCommandLine(argc, argv);
  if (rest.size() > 1) {
    return Fail(absl::InvalidArgumentError(absl::StrCat("unexpected argument '", rest[1], "'")));
  }

  pomcpe::ExperimentConfig base;
  base.domain = absl::GetFlag(FLAGS_domain);
  base.params = absl::GetFlag(FLAGS_params);
  base.episodes = absl::GetFlag(FLAGS_episodes);
  base.max_steps = absl::GetFlag(FLAGS_max_steps);
  base.sims_per_step = absl::GetFlag(FLAGS_sims_per_step);
  base.time_per_step = absl::Milliseconds(absl::GetFlag(FLAGS_time_per_step_ms));
  base.seed = absl::GetFlag(FLAGS_seed);
  base.threads = absl::GetFlag(FLAGS_threads);
  base.planner.particles = absl::GetFlag(FLAGS_particles);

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
  if (auto v = absl::GetFlag(FLAGS_entropy_decay)) settings.emplace_back("entropy_decay", *v);
  if (auto v = absl::GetFlag(FLAGS_recommendation)) settings.emplace_back("recommendation", *v);
  if (auto v = absl::GetFlag(FLAGS_entropy_gate_hard)) {
    settings.emplace_back("entropy_gate_hard", *v ? "true" : "false");
  }
  if (auto v = absl::GetFlag(FLAGS_entropy_gamma_discount)) {
    settings.emplace_back("entropy_gamma_discount", *v ? "true" : "false");
  }
  for (const auto& [key, value] : settings) {
    if (absl::Status s = pomcpe::SetOption(key, value, &base); !s.ok()) return Fail(s);
  }

  if (auto episode = absl::GetFlag(FLAGS_trace)) {
    auto result = pomcpe::TraceEpisode(base, *episode, std::cout);
    if (!result.ok()) return Fail(result.status());
    std::cout << absl::StrFormat("discounted %.4f  cumulative %.1f  steps %d\n",
                                 result->discounted, result->cumulative, result->steps);
    return 0;
  }

  std::vector<pomcpe::ExperimentConfig> configs = {base};
  const std::string grid = absl::GetFlag(FLAGS_grid);
  if (!grid.empty()) {
    auto expanded = pomcpe::ExpandGrid(base, grid);
    if (!expanded.ok()) return Fail(expanded.status());
    configs = *std::move(expanded);
  }

  const bool tty = isatty(STDERR_FILENO);
  std::vector<pomcpe::v1::ExperimentSummary> rows;
  for (size_t i = 0; i < configs.size(); ++i) {
    const std::string label = configs.size() > 1
                                  ? absl::StrFormat("config %d/%d", i + 1, configs.size())
                                  : std::string("episodes");
    auto summary = pomcpe::RunExperiment(configs[i], [&](int done) {
      if (tty) ShowProgress(label, done, configs[i].episodes);
    });
    if (!summary.ok()) return Fail(summary.status());
    rows.push_back(*std::move(summary));
  }
  if (rows.size() > 1) {
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      return a.mean_discounted() > b.mean_discounted();
    });
  }
  if (absl::GetFlag(FLAGS_json)) {
    for (const auto& r : rows) std::cout << pomcpe::ToJson(r) << "\n";
  } else {
    std::cout << pomcpe::FormatTable(rows);
  }
  return 0;
}
