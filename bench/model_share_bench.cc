// Copyright 2026 The pomcpe Authors.
//
// How close the search is to the cost of its model: BM_ModelShare times a
// search of 10 000 simulations from a fresh root and then the model alone
// doing the same work, the same number of Step calls along random paths of
// the search's mean length per simulation, made by Model::Rollout as a
// search's rollouts are (the model's rollout policy picks the actions where
// it has one; uniform actions elsewhere), from states of the initial
// distribution sampled before the clock starts.
// The counters are medians over the pairs:
//
//   model/search   the model's time over the search's;
//   outside_model  1 - model/search: the share of the search spent in the
//                  planner (selection, particles, the tree, POMCPe's sums),
//                  the figure held to at most one half;
//   search_ns/step, model_ns/step.
//
//   build/bin/pomcpe-bench --benchmark_filter='BM_ModelShare'

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_domains.h"
#include "bench/sample_stats.h"
#include "benchmark/benchmark.h"
#include "planner/planner.h"

namespace pomcpe {
namespace {

using Clock = std::chrono::steady_clock;

// `steps` Step calls on `model` as rollouts of at most `length` steps (a
// rollout also ends at a terminal state), from `starts` in turn, through
// Model::Rollout as the search calls it; returns the time taken.
double TimeModelAlone(const Model& model, const std::vector<State>& starts, int64_t steps,
                      int64_t length, Rng& rng) {
  double sink = 0;
  int64_t done = 0;
  size_t next_start = 0;
  const Clock::time_point start = Clock::now();
  while (done < steps) {
    const State s = starts[next_start++ % starts.size()];
    const int max_steps = static_cast<int>(std::min(length, steps - done));
    const Model::RolloutReturn r =
        model.Rollout(s, model.InitialMemory(), max_steps, model.discount(), rng);
    done += r.steps;
    sink += r.value;
  }
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
  benchmark::DoNotOptimize(sink);
  return ns;
}

void BM_ModelShare(benchmark::State& state, bench::Domain domain, Algorithm algorithm) {
  const std::shared_ptr<const Model> model = bench::Load(domain);
  if (model == nullptr) {
    state.SkipWithError("model failed to load");
    return;
  }
  Rng setup(11);
  std::vector<State> starts;
  for (int i = 0; i < 1000; ++i) starts.push_back(model->SampleInitialState(setup));
  std::vector<double> shares, search_per_step, model_per_step;
  for (auto _ : state) {
    absl::StatusOr<std::unique_ptr<Planner>> planner =
        Planner::Create(model, bench::Options(algorithm));
    if (!planner.ok()) {
      state.SkipWithError("planner setup failed");
      return;
    }
    Budget budget;
    budget.simulations = bench::kSimulations;
    const Clock::time_point start = Clock::now();
    absl::StatusOr<PlanResult> plan = (*planner)->Plan(budget);
    const double search_ns =
        std::chrono::duration<double, std::nano>(Clock::now() - start).count();
    if (!plan.ok() || plan->model_steps == 0) {
      state.SkipWithError("search failed");
      return;
    }
    const int64_t steps = plan->model_steps;
    const int64_t length = std::max<int64_t>(
        1, std::llround(static_cast<double>(steps) / static_cast<double>(plan->simulations)));
    Rng rng(static_cast<uint64_t>(shares.size()) + 1);
    const double model_ns = TimeModelAlone(*model, starts, steps, length, rng);
    shares.push_back(model_ns / search_ns);
    search_per_step.push_back(search_ns / static_cast<double>(steps));
    model_per_step.push_back(model_ns / static_cast<double>(steps));
  }
  if (shares.empty()) return;
  const double share = Median(shares);
  state.counters["model/search"] = share;
  state.counters["outside_model"] = 1.0 - share;
  state.counters["search_ns/step"] = Median(search_per_step);
  state.counters["model_ns/step"] = Median(model_per_step);
}

void RegisterAll() {
  for (const bench::Domain& d : bench::Domains()) {
    for (const auto& [algorithm, label] :
         {std::pair{Algorithm::kPomcp, "pomcp"}, std::pair{Algorithm::kPomcpe, "pomcpe"}}) {
      benchmark::RegisterBenchmark(
          (std::string("BM_ModelShare/") + label + "/" + d.label).c_str(), BM_ModelShare, d,
          algorithm)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(21);
    }
  }
}

const bool registered = (RegisterAll(), true);

}  // namespace
}  // namespace pomcpe
