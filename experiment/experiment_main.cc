// Copyright 2026 The pomcpe Authors.
//
// pomcpe-experiment: plays whole episodes in-process and prints a summary
// table, or with --json one JSON object per configuration. --grid runs every
// combination of the listed values and prints the rows best first (by mean
// discounted return).


#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "domains/plugins.h"
#include "domains/pomdp_file/writer.h"
#include "domains/registry.h"
#include "experiment/progress.h"
#include "experiment/run_flags.h"
#include "experiment/runner.h"
#include "port/usage.h"
#include "view/tree_format.h"
#include "view/tree_message.h"

ABSL_FLAG(int, threads, 2, "episodes played in parallel");
ABSL_FLAG(bool, json, false, "print JSON (one object per line) instead of a table");
ABSL_FLAG(std::optional<int>, trace, std::nullopt,
          "play only episode N (0-based, same seeds as in a full run) and print every step");
ABSL_FLAG(std::string, tree_dot, "",
          "with --trace: write the search tree at every step, as Graphviz, to "
          "DIR/step-NNN.dot (render: dot -Tsvg DIR/step-001.dot > tree.svg)");
ABSL_FLAG(int, tree_depth, 2, "with --tree_dot: action levels drawn below the root, in [1, 100]");
ABSL_FLAG(int, tree_max_nodes, 60, "with --tree_dot: at most this many nodes per picture");
ABSL_FLAG(int64_t, tree_min_visits, 0, "with --tree_dot: leave out nodes visited fewer times");
ABSL_FLAG(std::string, export_pomdp, "",
          "write the --domain / --params model as a .pomdp file to this path and exit "
          "(domains that can list their states: tiger, long_hallway, rocksample, pomdp_file)");
ABSL_FLAG(std::string, grid, "",
          "grid search, e.g. 'c=10,20,50;e=0,100,500': every combination, best first");

namespace {

int Fail(const absl::Status& status) {
  // The code and the message: a status's payloads are for the program.
  std::cerr << "pomcpe-experiment: " << absl::StatusCodeToString(status.code()) << ": "
            << status.message() << "\n";
  return 2;
}

// Writes the configured domain as a .pomdp file.
int Export(const pomcpe::ExperimentConfig& config, const std::string& path) {
  absl::StatusOr<std::unique_ptr<pomcpe::Model>> model =
      pomcpe::MakeModel(config.domain, config.params);
  if (!model.ok()) return Fail(model.status());
  absl::StatusOr<std::string> text = pomcpe::WritePomdp(
      **model, absl::StrCat("Exported by pomcpe-experiment from --domain=", config.domain,
                            " --params=", config.params));
  if (!text.ok()) return Fail(text.status());
  std::ofstream out(path, std::ios::binary);
  out << *text;
  out.close();
  if (!out) return Fail(absl::PermissionDeniedError(absl::StrCat("cannot write ", path)));
  std::cerr << "wrote " << path << " (" << (*model)->num_states() << " states, "
            << text->size() << " bytes)\n";
  return 0;
}

// The --tree_dot inspector: one Graphviz file per step in `dir`.
absl::StatusOr<pomcpe::TreeInspector> TreeDotWriter(const std::string& dir) {
  pomcpe::TreeQuery query;
  query.max_depth = absl::GetFlag(FLAGS_tree_depth);
  query.max_nodes = absl::GetFlag(FLAGS_tree_max_nodes);
  query.min_visits = absl::GetFlag(FLAGS_tree_min_visits);
  if (query.max_depth < 1 || query.max_depth > 100) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tree_depth must be in [1, 100], got ", query.max_depth));
  }
  if (query.max_nodes < 1 || query.max_nodes > 10000) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tree_max_nodes must be in [1, 10000], got ", query.max_nodes));
  }
  if (query.min_visits < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tree_min_visits must be >= 0, got ", query.min_visits));
  }
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    return absl::PermissionDeniedError(
        absl::StrCat("cannot create --tree_dot directory ", dir, ": ", error.message()));
  }
  return [dir, query](int step, const pomcpe::Model& model,
                      const pomcpe::Planner& planner) -> absl::Status {
    pomcpe::v1::Tree tree;
    pomcpe::AppendTreeMessage(planner.Tree(query), model, &tree);
    const std::string path = absl::StrFormat("%s/step-%03d.dot", dir, step);
    std::ofstream out(path, std::ios::binary);
    out << pomcpe::TreeDot(tree);
    out.close();
    if (!out) return absl::PermissionDeniedError(absl::StrCat("cannot write ", path));
    return absl::OkStatus();
  };
}

}  // namespace

int main(int argc, char** argv) {
  pomcpe::SetUsage(
      "plays POMCP / POMCPe episodes in-process.\n"
      "  pomcpe-experiment --domain=long_hallway --params=k1=1,k2=1 --episodes=100\n"
      "  pomcpe-experiment --grid='c=20,50,100;e=100,500' --json\n"
      "  pomcpe-experiment --trace=0 --tree_dot=trees   # the tree at every step");
  std::vector<char*> rest = absl::ParseCommandLine(argc, argv);
  if (rest.size() > 1) {
    return Fail(absl::InvalidArgumentError(absl::StrCat("unexpected argument '", rest[1], "'")));
  }

  if (absl::Status s = pomcpe::LoadDomainPluginsFromFlag(absl::GetFlag(FLAGS_domain_plugins));
      !s.ok()) {
    return Fail(s);
  }
  absl::StatusOr<pomcpe::ExperimentConfig> config = pomcpe::ExperimentConfigFromFlags();
  if (!config.ok()) return Fail(config.status());
  pomcpe::ExperimentConfig base = *std::move(config);
  base.threads = absl::GetFlag(FLAGS_threads);
  if (const std::string path = absl::GetFlag(FLAGS_export_pomdp); !path.empty()) {
    return Export(base, path);
  }

  const std::string tree_dot = absl::GetFlag(FLAGS_tree_dot);
  if (!tree_dot.empty() && !absl::GetFlag(FLAGS_trace)) {
    return Fail(absl::InvalidArgumentError("--tree_dot draws a traced episode: add --trace=N"));
  }
  if (auto episode = absl::GetFlag(FLAGS_trace)) {
    pomcpe::TreeInspector inspect;
    if (!tree_dot.empty()) {
      absl::StatusOr<pomcpe::TreeInspector> writer = TreeDotWriter(tree_dot);
      if (!writer.ok()) return Fail(writer.status());
      inspect = *std::move(writer);
    }
    auto result = pomcpe::TraceEpisode(base, *episode, std::cout, inspect);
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

  std::vector<pomcpe::v1::ExperimentSummary> rows;
  for (size_t i = 0; i < configs.size(); ++i) {
    const std::string label = configs.size() > 1
                                  ? absl::StrFormat("config %d/%d", i + 1, configs.size())
                                  : std::string("episodes");
    pomcpe::ProgressBar progress(label, configs[i].episodes);
    auto summary = pomcpe::RunExperiment(
        configs[i], [&](int done, const pomcpe::EpisodeResult& last) {
          progress.Finished(done, last);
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
