// Copyright 2026 The pomcpe Authors.
//
// What a domain plugin's model step costs against the same model compiled
// into the binary, and against its .pomdp export (a table-driven file
// model): the Tag example (examples/plugins/tag/tag.cc) three ways.
//
//   build/bin/pomcpe-bench --benchmark_filter=BM_PluginStepCost
//
// Each iteration is a pair of POMCPe searches of 10 000 simulations from a
// fresh root at seed 1, the compiled-in model and the other one, in
// alternating order; the counters are medians of the per-pair ratios.
// The plugin and the compiled-in model are the same source and build the
// same tree, so their ratio of times is the cost of the plugin boundary;
// the export samples its rows differently and builds another tree, so it is
// compared per model step.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "bench/sample_stats.h"
#include "domains/plugins.h"
#include "domains/pomdp_file/writer.h"
#include "domains/registry.h"
#include "planner/planner.h"
#include "pomcpe/plugin.h"

// examples/plugins/tag/tag.cc compiled into this binary, its entry point
// renamed (bench/CMakeLists.txt) so that it does not meet the plugin's.
extern "C" int pomcpe_tag_compiled_in(int host_abi_version, pomcpe::DomainRegistrar* registrar);

namespace pomcpe {
namespace {

class Collector final : public DomainRegistrar {
 public:
  void Add(PluginDomain domain) override { domains.push_back(std::move(domain)); }
  std::vector<PluginDomain> domains;
};

std::shared_ptr<const Model> CompiledIn() {
  Collector collector;
  if (pomcpe_tag_compiled_in(kDomainPluginAbiVersion, &collector) != kDomainPluginAbiVersion ||
      collector.domains.size() != 1) {
    return nullptr;
  }
  absl::StatusOr<std::unique_ptr<Model>> model = collector.domains[0].factory({});
  return model.ok() ? std::shared_ptr<const Model>(*std::move(model)) : nullptr;
}

std::shared_ptr<const Model> Plugin() {
  if (!LoadDomainPlugins(TAG_PLUGIN).ok()) return nullptr;
  absl::StatusOr<std::unique_ptr<Model>> model = MakeModel("tag", "");
  return model.ok() ? std::shared_ptr<const Model>(*std::move(model)) : nullptr;
}

std::shared_ptr<const Model> Export(const Model& tag) {
  absl::StatusOr<std::string> text = WritePomdp(tag, "Tag, exported for the benchmark");
  if (!text.ok()) return nullptr;
  absl::StatusOr<std::unique_ptr<Model>> model =
      MakePomdpModelFromText("rollout=random", *text, "tag.pomdp");
  return model.ok() ? std::shared_ptr<const Model>(*std::move(model)) : nullptr;
}

struct Search {
  double ns = 0;
  int64_t simulations = 0, model_steps = 0;
};

Search Timed(const std::shared_ptr<const Model>& model) {
  PlannerOptions options;
  options.particles = 1000;
  options.seed = 1;
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, options);
  if (!planner.ok()) return {};
  Budget budget;
  budget.simulations = 10'000;
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<PlanResult> plan = (*planner)->Plan(budget);
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  if (!plan.ok()) return {};
  return {ns, plan->simulations, plan->model_steps};
}

// `other`: "plugin" or "export".
void BM_PluginStepCost(benchmark::State& state, const std::string& other) {
  const std::shared_ptr<const Model> compiled_in = CompiledIn();
  const std::shared_ptr<const Model> plugin = Plugin();
  if (compiled_in == nullptr || plugin == nullptr) {
    state.SkipWithError("the Tag model failed to load");
    return;
  }
  const std::shared_ptr<const Model> them = other == "plugin" ? plugin : Export(*plugin);
  if (them == nullptr) {
    state.SkipWithError("the export failed");
    return;
  }
  std::vector<double> time_ratio, step_ratio, sims_per_sec[2];
  int64_t pair = 0;
  for (auto _ : state) {
    Search searches[2];
    for (int k = 0; k < 2; ++k) {
      const int i = (pair + k) % 2;  // alternate which goes first
      searches[i] = Timed(i == 0 ? compiled_in : them);
    }
    ++pair;
    if (searches[0].model_steps == 0 || searches[1].model_steps == 0) {
      state.SkipWithError("search failed");
      return;
    }
    time_ratio.push_back(searches[1].ns / searches[0].ns);
    step_ratio.push_back((searches[1].ns / searches[1].model_steps) /
                         (searches[0].ns / searches[0].model_steps));
    for (int i = 0; i < 2; ++i) {
      sims_per_sec[i].push_back(searches[i].simulations / (searches[i].ns * 1e-9));
    }
  }
  if (time_ratio.empty()) return;
  state.counters[other + "/compiled_in time"] = Median(time_ratio);
  state.counters[other + "/compiled_in per step"] = Median(step_ratio);
  state.counters["compiled_in sims/s"] = Median(sims_per_sec[0]);
  state.counters[other + " sims/s"] = Median(sims_per_sec[1]);
}

const bool registered = [] {
  for (const char* other : {"plugin", "export"}) {
    benchmark::RegisterBenchmark((std::string("BM_PluginStepCost/tag/") + other).c_str(),
                                 BM_PluginStepCost, std::string(other))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(31);
  }
  return true;
}();

}  // namespace
}  // namespace pomcpe
