// Copyright 2026 The pomcpe Authors.
//
// The search loop in pomcpe-bench: simulations per second of POMCP and
// POMCPe on every built-in domain and a .pomdp model, from a fresh root and
// from a root reused after three steps (Plan, Advance); the entropy update alone; Advance with
// its rejection top-up; and the tree's memory.
//
// Every run is seeded (seed 1), so an iteration does the same work each time
// and across builds: a change in time is a change in cost, not in the tree.
//
//   build/bin/pomcpe-bench --benchmark_filter='BM_Plan' --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
//
//   build/bin/pomcpe-bench --benchmark_filter='BM_PlanBound'   (leaves by the belief bound)
//   build/bin/pomcpe-bench --benchmark_filter='BM_PairedStepCost'
//   build/bin/pomcpe-bench --benchmark_filter='BM_SearchThreadsScaling'
//     (fresh and reused: new planners for each pair; session: one pair of
//     planners through whole episodes, as a server session keeps them)
//
// Counters: sims/s and steps/s (generative-model calls, tree and rollout
// alike), steps/sim, s/step (the time per model call, the figure POMCPe's
// bookkeeping is held to), and for the tree after one Plan: nodes, bytes per
// belief node (with its action nodes) and heap bytes per stored particle.

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "bench/bench_domains.h"
#include "bench/sample_stats.h"
#include "planner/entropy.h"
#include "planner/particle_counts.h"
#include "planner/planner.h"

namespace pomcpe {
namespace {

using bench::Domain;
using bench::Domains;
using bench::kSimulations;
using bench::Load;
using bench::Options;

std::unique_ptr<Planner> NewPlanner(const std::shared_ptr<const Model>& model,
                                    const PlannerOptions& options) {
  absl::StatusOr<std::unique_ptr<Planner>> p = Planner::Create(model, options);
  return p.ok() ? *std::move(p) : nullptr;
}

std::unique_ptr<Planner> NewPlanner(const std::shared_ptr<const Model>& model,
                                    Algorithm algorithm) {
  return NewPlanner(model, Options(algorithm));
}

// A planner three real steps into an episode, each after a search of
// kSimulations: the state a session's Plans start from once it runs. Three,
// not one: the tree's two arrays (planner/node_arena.h) have then both been
// grown and recycled, as they are in a long session, so the timed search
// measures the search and not the first touch of fresh pages, which costs
// more than the search itself in a short benchmark (docs/performance.md).
std::unique_ptr<Planner> AdvancedPlanner(const std::shared_ptr<const Model>& model,
                                         const PlannerOptions& options) {
  std::unique_ptr<Planner> planner = NewPlanner(model, options);
  if (planner == nullptr) return nullptr;
  Rng world(7);
  State s = model->SampleInitialState(world);
  for (int step = 0; step < 3; ++step) {
    Budget budget;
    budget.simulations = kSimulations;
    absl::StatusOr<PlanResult> plan = planner->Plan(budget);
    if (!plan.ok()) return nullptr;
    const StepResult r = model->Step(s, plan->best_action, world);
    if (r.terminal || !planner->Advance(plan->best_action, r.observation).ok() ||
        planner->terminal()) {
      return nullptr;
    }
    s = r.next;
  }
  return planner;
}

std::unique_ptr<Planner> AdvancedPlanner(const std::shared_ptr<const Model>& model,
                                         Algorithm algorithm) {
  return AdvancedPlanner(model, Options(algorithm));
}

void ReportTree(benchmark::State& state, const Planner& planner) {
  const MemoryReport m = planner.Memory();
  const double actions = static_cast<double>(planner.model().num_actions());
  state.counters["nodes"] = static_cast<double>(m.belief_nodes);
  state.counters["B/node"] = static_cast<double>(m.belief_node_bytes) +
                             actions * static_cast<double>(m.action_node_bytes);
  state.counters["B/particle"] =
      m.stored_particles > 0
          ? static_cast<double>(m.particle_heap_bytes) / static_cast<double>(m.stored_particles)
          : 0.0;
}

void BM_Plan(benchmark::State& state, Domain domain, PlannerOptions options, bool reused) {
  const std::shared_ptr<const Model> model = Load(domain);
  if (model == nullptr) {
    state.SkipWithError("model failed to load");
    return;
  }
  int64_t sims = 0, steps = 0;
  std::unique_ptr<Planner> last;
  for (auto _ : state) {
    state.PauseTiming();
    last.reset();
    std::unique_ptr<Planner> planner =
        reused ? AdvancedPlanner(model, options) : NewPlanner(model, options);
    if (planner == nullptr) {
      state.ResumeTiming();
      state.SkipWithError("planner setup failed");
      break;
    }
    Budget budget;
    budget.simulations = kSimulations;
    state.ResumeTiming();
    absl::StatusOr<PlanResult> plan = planner->Plan(budget);
    state.PauseTiming();
    if (plan.ok()) {
      sims += plan->simulations;
      steps += plan->model_steps;
    }
    last = std::move(planner);
    state.ResumeTiming();
  }
  using benchmark::Counter;
  state.counters["sims/s"] = Counter(static_cast<double>(sims), Counter::kIsRate);
  state.counters["steps/s"] = Counter(static_cast<double>(steps), Counter::kIsRate);
  state.counters["s/step"] =
      Counter(static_cast<double>(steps), Counter::kIsRate | Counter::kInvert);
  state.counters["steps/sim"] = sims > 0 ? static_cast<double>(steps) / sims : 0.0;
  if (last != nullptr) ReportTree(state, *last);
}

// POMCPe's cost per model step over POMCP's, measured in pairs: each
// iteration runs one POMCP and one POMCPe search of kSimulations (from the
// same kind of root, in alternating order) and the counter is the median of
// the per-pair ratios of time per model step. A shared machine's speed
// drifts between runs of a second by more than the difference measured
// (BM_Plan's repetitions of the two algorithms can disagree by as much, even
// interleaved); two searches 20 ms apart see the same machine, so the ratio
// of a pair is the cost.
void BM_PairedStepCost(benchmark::State& state, Domain domain, bool reused) {
  const std::shared_ptr<const Model> model = Load(domain);
  if (model == nullptr) {
    state.SkipWithError("model failed to load");
    return;
  }
  using Clock = std::chrono::steady_clock;
  std::vector<double> ratios, pomcp_ns, pomcpe_ns, pomcp_steps, pomcpe_steps;
  int64_t pair = 0;
  for (auto _ : state) {
    std::unique_ptr<Planner> planners[2];
    const Algorithm algorithms[2] = {Algorithm::kPomcp, Algorithm::kPomcpe};
    for (int i = 0; i < 2; ++i) {
      planners[i] = reused ? AdvancedPlanner(model, algorithms[i])
                           : NewPlanner(model, algorithms[i]);
    }
    if (planners[0] == nullptr || planners[1] == nullptr) {
      state.SkipWithError("planner setup failed");
      break;
    }
    double ns_per_step[2] = {0, 0}, steps_per_sim[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const int i = (pair + k) % 2;  // alternate which goes first
      Budget budget;
      budget.simulations = kSimulations;
      const Clock::time_point start = Clock::now();
      absl::StatusOr<PlanResult> plan = planners[i]->Plan(budget);
      const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
      if (!plan.ok() || plan->model_steps == 0) {
        state.SkipWithError("search failed");
        return;
      }
      ns_per_step[i] = ns / static_cast<double>(plan->model_steps);
      steps_per_sim[i] = static_cast<double>(plan->model_steps) /
                         static_cast<double>(plan->simulations);
    }
    ++pair;
    ratios.push_back(ns_per_step[1] / ns_per_step[0]);
    pomcp_ns.push_back(ns_per_step[0]);
    pomcpe_ns.push_back(ns_per_step[1]);
    pomcp_steps.push_back(steps_per_sim[0]);
    pomcpe_steps.push_back(steps_per_sim[1]);
  }
  if (ratios.empty()) return;
  state.counters["pomcpe/pomcp"] = Median(ratios);
  state.counters["pomcp_ns/step"] = Median(pomcp_ns);
  state.counters["pomcpe_ns/step"] = Median(pomcpe_ns);
  state.counters["pomcp_steps/sim"] = Median(pomcp_steps);
  state.counters["pomcpe_steps/sim"] = Median(pomcpe_steps);
}

// Three steps of an episode for both planners: each searches kSimulations,
// the first one's action is taken, and both advance by its observation.
bool SameSteps(const Model& model, Planner* first, Planner* second) {
  Rng world(7);
  State s = model.SampleInitialState(world);
  for (int step = 0; step < 3; ++step) {
    Budget budget;
    budget.simulations = kSimulations;
    absl::StatusOr<PlanResult> plan = first->Plan(budget);
    if (!plan.ok() || !second->Plan(budget).ok()) return false;
    const StepResult r = model.Step(s, plan->best_action, world);
    if (r.terminal || !first->Advance(plan->best_action, r.observation).ok() ||
        !second->Advance(plan->best_action, r.observation).ok() || first->terminal() ||
        second->terminal()) {
      return false;
    }
    s = r.next;
  }
  return true;
}

// The pairs of BM_SearchThreadsScaling and BM_SearchThreadsSession: each
// gives a one-thread and a two-thread planner the same 20 ms, in alternating
// order, and records the ratio of their simulations and model steps.
struct ScalingPairs {
  std::vector<double> ratios, step_ratios, one, two;
  int64_t pair = 0;

  // A one-thread and a two-thread POMCPe planner (`parallel` for the second).
  static void MakePlanners(const std::shared_ptr<const Model>& model, ParallelSearch parallel,
                           std::unique_ptr<Planner> (&planners)[2]) {
    for (int i = 0; i < 2; ++i) {
      PlannerOptions o = Options(Algorithm::kPomcpe);
      o.search_threads = i + 1;
      o.parallel_search = parallel;
      planners[i] = NewPlanner(model, o);
    }
  }

  // One pair; false (the benchmark skipped) when a search fails. The
  // one-thread planner's recommendation goes to *action when given.
  bool Run(benchmark::State& state, std::unique_ptr<Planner> (&planners)[2],
           int* action = nullptr) {
    double sims[2] = {0, 0}, steps[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const int i = (pair + k) % 2;
      Budget budget;
      budget.time = absl::Milliseconds(20);
      absl::StatusOr<PlanResult> plan = planners[i]->Plan(budget);
      if (!plan.ok()) {
        state.SkipWithError("search failed");
        return false;
      }
      sims[i] = static_cast<double>(plan->simulations);
      steps[i] = static_cast<double>(plan->model_steps);
      if (i == 0 && action != nullptr) *action = plan->best_action;
    }
    ++pair;
    ratios.push_back(sims[1] / sims[0]);
    step_ratios.push_back(steps[1] / steps[0]);
    one.push_back(sims[0] / 0.020);
    two.push_back(sims[1] / 0.020);
    return true;
  }

  // The counters: medians over the pairs (the target is 2/1 >= 1.8).
  void Report(benchmark::State& state) const {
    if (ratios.empty()) return;
    state.counters["2/1"] = Median(ratios);
    state.counters["2/1_steps"] = Median(step_ratios);
    state.counters["sims/s_1"] = Median(one);
    state.counters["sims/s_2"] = Median(two);
  }
};

// search_threads=2 against 1, in pairs: each iteration gives a one-thread
// planner and a two-thread planner (POMCPe, fresh or three steps in; two
// trees or one shared tree) the same 20 ms and counts their simulations and
// model steps; the counter is the median of the per-pair ratios (the target
// is >= 1.8 on 2 cores).
void BM_SearchThreadsScaling(benchmark::State& state, Domain domain, bool reused,
                             ParallelSearch parallel) {
  const std::shared_ptr<const Model> model = Load(domain);
  if (model == nullptr) {
    state.SkipWithError("model failed to load");
    return;
  }
  ScalingPairs pairs;
  for (auto _ : state) {
    std::unique_ptr<Planner> planners[2];
    ScalingPairs::MakePlanners(model, parallel, planners);
    // Reused: both take the same three steps (the one-tree planner's
    // actions), so that both search the same belief; steps of their own
    // would put them in different places, with rollouts of different length.
    if (reused && !SameSteps(*model, planners[0].get(), planners[1].get())) {
      planners[0].reset();
    }
    if (planners[0] == nullptr || planners[1] == nullptr) {
      state.SkipWithError("planner setup failed");
      return;
    }
    if (!pairs.Run(state, planners)) return;
  }
  pairs.Report(state);
}

// The same pairs as a session sees them: one one-thread and one two-thread
// planner live through whole episodes, each step a 20 ms Plan for each, then
// the same Advance for both (the one-tree planner's action); a new pair
// starts when an episode ends. Unlike the fresh and reused rows, whose
// planners are new in every pair (so their memory is new too), this keeps
// each planner's arrays and allocator arenas from step to step, as a
// server's session does. The counters are the fresh and reused rows'.
void BM_SearchThreadsSession(benchmark::State& state, Domain domain, ParallelSearch parallel) {
  const std::shared_ptr<const Model> model = Load(domain);
  if (model == nullptr) {
    state.SkipWithError("model failed to load");
    return;
  }
  ScalingPairs pairs;
  std::unique_ptr<Planner> planners[2];
  Rng world(7);
  State s = 0;
  for (auto _ : state) {
    if (planners[0] == nullptr) {
      ScalingPairs::MakePlanners(model, parallel, planners);
      if (planners[0] == nullptr || planners[1] == nullptr) {
        state.SkipWithError("planner setup failed");
        return;
      }
      s = model->SampleInitialState(world);
    }
    int action = 0;
    if (!pairs.Run(state, planners, &action)) return;
    const StepResult r = model->Step(s, action, world);
    s = r.next;
    if (r.terminal || !planners[0]->Advance(action, r.observation).ok() ||
        !planners[1]->Advance(action, r.observation).ok() || planners[0]->terminal() ||
        planners[1]->terminal()) {
      planners[0].reset();
      planners[1].reset();
    }
  }
  pairs.Report(state);
}

// The O(1) entropy update of Proposition 1 on a skewed multiset, against the
// same additions without it.
void BM_ParticleAdd(benchmark::State& state, bool track_entropy) {
  Rng rng(1);
  ParticleCounts counts;
  for (auto _ : state) {
    // Geometric-like state distribution: a few heavy states, a long tail.
    const State s = static_cast<State>(__builtin_ctzll(rng.Next() | (uint64_t{1} << 40)));
    counts.Add(s, track_entropy);
    if (counts.total() >= 1'000'000) {
      state.PauseTiming();
      counts = ParticleCounts();
      state.ResumeTiming();
    }
  }
  benchmark::DoNotOptimize(counts.entropy());
}

// The update alone, on counts within the tables (n < 4096, as in almost
// every tree node) and beyond them.
void BM_EntropyAfterAdd(benchmark::State& state, int64_t base) {
  double h = 0.5;
  int64_t n = 0, c = 3;
  for (auto _ : state) {
    h = EntropyAfterAdd(h, base + n, c);
    benchmark::DoNotOptimize(h);
    n = (n + 1) & 1023;
    c = (c + 7) & 255;
  }
}

// Advance after a search of `searched` simulations: after a short one the
// child holds few particles and the top-up samples most of the 1 000; after
// a full one Advance also moves the kept subtree and frees the rest.
constexpr int64_t kBigTreeSimulations = 300'000;

void BM_AdvanceWithTopUp(benchmark::State& state, Domain domain, Algorithm algorithm,
                         int64_t searched) {
  const std::shared_ptr<const Model> model = Load(domain);
  if (model == nullptr) {
    state.SkipWithError("model failed to load");
    return;
  }
  int64_t added = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Planner> planner = NewPlanner(model, algorithm);
    Budget budget;
    budget.simulations = searched;
    absl::StatusOr<PlanResult> plan = planner->Plan(budget);
    Rng world(7);
    const StepResult step =
        model->Step(model->SampleInitialState(world), plan->best_action, world);
    int64_t before = 0;
    for (const RootChild& c : planner->TEST_RootChildren(plan->best_action)) {
      if (c.observation == step.observation) before = c.particles->total();
    }
    state.ResumeTiming();
    const absl::Status advanced = planner->Advance(plan->best_action, step.observation);
    state.PauseTiming();
    if (!advanced.ok()) {
      state.ResumeTiming();
      state.SkipWithError("advance failed");
      break;
    }
    added += planner->TEST_root_particles().total() - before;
    planner.reset();
    state.ResumeTiming();
  }
  state.counters["topped_up/s"] =
      benchmark::Counter(static_cast<double>(added), benchmark::Counter::kIsRate);
}

void RegisterAll() {
  for (const Domain& d : Domains()) {
    for (const auto& [algorithm, label] :
         {std::pair{Algorithm::kPomcp, "pomcp"}, std::pair{Algorithm::kPomcpe, "pomcpe"}}) {
      for (bool reused : {false, true}) {
        benchmark::RegisterBenchmark(
            (std::string("BM_Plan/") + label + "/" + d.label + (reused ? "/reused" : "/fresh"))
                .c_str(),
            BM_Plan, d, Options(algorithm), reused)
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime()
            ->UseRealTime();
      }
      // The same search with the belief bound at the leaves, on the domains
      // small enough for auto to choose it (RockSample's bound is not).
      if (std::string(d.label).rfind("rocksample", 0) != 0) {
        PlannerOptions bound = Options(algorithm);
        bound.leaf_value = LeafValue::kBeliefBound;
        benchmark::RegisterBenchmark(
            (std::string("BM_PlanBound/") + label + "/" + d.label + "/fresh").c_str(), BM_Plan,
            d, bound, false)
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime()
            ->UseRealTime();
      }
      // RockSample also after a search of about what 1 s gives, where the
      // kept subtree is millions of action nodes.
      std::vector<int64_t> sizes = {200, kSimulations};
      if (std::string(d.label).rfind("rocksample", 0) == 0) sizes.push_back(kBigTreeSimulations);
      for (int64_t searched : sizes) {
        benchmark::RegisterBenchmark((std::string("BM_AdvanceWithTopUp/") + label + "/" +
                                      d.label + "/after_" + std::to_string(searched))
                                         .c_str(),
                                     BM_AdvanceWithTopUp, d, algorithm, searched)
            ->Unit(benchmark::kMicrosecond)
            // Each iteration first searches `searched` simulations, untimed:
            // a fixed count keeps the wall time of the long setup bounded.
            ->Iterations(searched >= kBigTreeSimulations ? 10 : searched > 1000 ? 40 : 2000);
      }
    }
  }
  // The paired benchmarks count pairs, not time: a reused pair's setup is
  // six more searches.
  for (const Domain& d : Domains()) {
    for (bool reused : {false, true}) {
      const std::string root = std::string(d.label) + (reused ? "/reused" : "/fresh");
      benchmark::RegisterBenchmark(("BM_PairedStepCost/" + root).c_str(), BM_PairedStepCost, d,
                                   reused)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(reused ? 15 : 31);
      for (ParallelSearch parallel : {ParallelSearch::kRootTrees, ParallelSearch::kSharedTree}) {
        benchmark::RegisterBenchmark(
            ("BM_SearchThreadsScaling/" + root + "/" + ParallelSearchName(parallel)).c_str(),
            BM_SearchThreadsScaling, d, reused, parallel)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(reused ? 11 : 25);
      }
    }
    for (ParallelSearch parallel : {ParallelSearch::kRootTrees, ParallelSearch::kSharedTree}) {
      benchmark::RegisterBenchmark((std::string("BM_SearchThreadsScaling/") + d.label +
                                    "/session/" + ParallelSearchName(parallel))
                                       .c_str(),
                                   BM_SearchThreadsSession, d, parallel)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(40);
    }
  }
  benchmark::RegisterBenchmark("BM_ParticleAdd/entropy", BM_ParticleAdd, true);
  benchmark::RegisterBenchmark("BM_ParticleAdd/plain", BM_ParticleAdd, false);
  benchmark::RegisterBenchmark("BM_EntropyAfterAdd/small_counts", BM_EntropyAfterAdd, 1000);
  benchmark::RegisterBenchmark("BM_EntropyAfterAdd/large_counts", BM_EntropyAfterAdd, 100000);
}

const bool registered = (RegisterAll(), true);

}  // namespace
}  // namespace pomcpe
