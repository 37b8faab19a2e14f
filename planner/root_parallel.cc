// Copyright 2026 The pomcpe Authors.
//
// Root parallelisation (Chaslot, Winands & van den Herik, "Parallel
// Monte-Carlo Tree Search", CG 2008): search_threads independent trees, one
// per thread, whose root statistics are merged to choose the action. Each
// tree keeps its own particles, generator and node arrays, so the threads
// share nothing but the (immutable) model while they search: no locks, no
// virtual loss, and each tree's search is exactly the single-threaded one.

#include "planner/root_parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <utility>
#include <vector>

#include "planner/search.h"
#include "planner/tree_search.h"
#include "port/worker_threads.h"

namespace pomcpe {

RootParallelSearch::RootParallelSearch(const std::shared_ptr<const Model>& model,
                                       const PlannerOptions& options,
                                       const std::shared_ptr<const BeliefBound>& bound, int trees)
    : Search(std::make_unique<TreeSearch>(model, options, bound)) {
  for (int i = 1; i < trees; ++i) {
    PlannerOptions w = options;
    w.search_threads = 1;
    w.seed = DeriveSeed(options.seed, static_cast<uint64_t>(i));
    others_.push_back(std::make_unique<TreeSearch>(model, w, bound));
  }
}

PlanResult RootParallelSearch::Plan(const Budget& budget) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  // This thread polls the caller's hooks (should_stop may block or take
  // locks: it is not for other threads) and stops the others when it stops.
  std::atomic<bool> stop{false};
  Budget mine = budget;
  // When another tree's model throws, this one stops too (within the
  // millisecond should_stop is polled in).
  mine.should_stop = [&stop, &budget] {
    return stop.load(std::memory_order_relaxed) || (budget.should_stop && budget.should_stop());
  };
  Budget theirs = budget;
  theirs.should_stop = nullptr;
  theirs.cancel = &stop;
  const int64_t trees = static_cast<int64_t>(others_.size()) + 1;
  if (budget.simulations > 0) {
    mine.simulations = theirs.simulations = (budget.simulations + trees - 1) / trees;
  }
  std::vector<PlanResult> parts(others_.size() + 1);
  std::vector<bool> searched(others_.size(), false);
  // A tree whose model throws stops the others (WorkerThreads raises
  // `stop`), and the exception goes on to the Planner once all have ended.
  WorkerThreads threads(&stop);
  for (size_t i = 0; i < others_.size(); ++i) {
    if (others_[i]->terminal()) continue;
    searched[i] = true;
    threads.Start([this, i, &theirs, &parts] { parts[i + 1] = others_[i]->Plan(theirs); });
  }
  parts[0] = mutable_first().Plan(mine);
  // A tree that ran its share of a simulation budget leaves the others to
  // finish theirs (so that the result depends on the seed only); one that
  // stopped for time or a cancellation stops them too.
  const bool ran_its_share = mine.simulations > 0 && parts[0].simulations >= mine.simulations;
  if (!ran_its_share) stop.store(true, std::memory_order_relaxed);
  threads.Join();
  std::vector<PlanResult> done = {parts[0]};
  for (size_t i = 0; i < others_.size(); ++i) {
    if (searched[i]) done.push_back(parts[i + 1]);
  }
  PlanResult result = Merge(done);
  result.stopped_early = parts[0].stopped_early;
  result.elapsed = absl::FromChrono(Clock::now() - start);
  return result;
}

PlanResult RootParallelSearch::Merge(const std::vector<PlanResult>& parts) const {
  PlanResult out = parts[0];
  out.simulations = out.model_steps = out.nodes = 0;
  out.max_depth = 0;
  out.tree_full = false;
  struct Sums {
    int64_t visits = 0;
    double q = 0, dh = 0, max_dh = 0;
  };
  std::vector<Sums> sums(out.actions.size());
  for (const PlanResult& p : parts) {
    out.simulations += p.simulations;
    out.model_steps += p.model_steps;
    out.nodes += p.nodes;
    out.max_depth = std::max(out.max_depth, p.max_depth);
    out.tree_full = out.tree_full || p.tree_full;
    for (size_t a = 0; a < p.actions.size() && a < sums.size(); ++a) {
      const double v = static_cast<double>(p.actions[a].visits);
      sums[a].visits += p.actions[a].visits;
      sums[a].q += v * p.actions[a].q;
      sums[a].dh += v * p.actions[a].dh;
      sums[a].max_dh += v * p.actions[a].max_dh;
    }
  }
  for (size_t a = 0; a < sums.size(); ++a) {
    ActionStats& x = out.actions[a];
    x.visits = sums[a].visits;
    const double v = static_cast<double>(sums[a].visits);
    x.q = v > 0 ? sums[a].q / v : 0.0;
    x.dh = v > 0 ? sums[a].dh / v : 0.0;
    x.max_dh = v > 0 ? sums[a].max_dh / v : 0.0;
  }
  out.best_action = first().Recommend(out.actions);
  return out;
}

void RootParallelSearch::CommitAdvance(PendingAdvance pending) {
  const int action = pending.action;
  const Observation observation = pending.observation;
  // One flag per tree, written by that tree's thread only and read after
  // the join.
  std::vector<char> lost(others_.size(), 0);
  {
    WorkerThreads threads;
    for (size_t i = 0; i < others_.size(); ++i) {
      TreeSearch* worker = others_[i].get();
      char* lost_i = &lost[i];
      threads.Start([worker, lost_i, action, &observation] {
        // The first tree's step is made already: a tree whose model throws
        // now loses its own tree, like one that cannot explain the step.
        try {
          *lost_i = worker->Advance(action, observation).ok() ? 0 : 1;
        } catch (...) {
          *lost_i = 1;
        }
      });
    }
    mutable_first().Commit(std::move(pending));
    threads.Join();
  }
  // A failed Advance changes nothing, so restarting after it is the same as
  // restarting instead of it.
  for (size_t i = 0; i < others_.size(); ++i) {
    if (lost[i]) others_[i]->RestartFrom(first());
  }
}

PlanResult RootParallelSearch::Statistics() const {
  std::vector<PlanResult> parts = {first().Statistics()};
  for (const auto& w : others_) parts.push_back(w->Statistics());
  return Merge(parts);
}

void RootParallelSearch::Restore(const ParticleCounts& particles, uint64_t memory, const Rng& rng,
                                 uint64_t stream) {
  Search::Restore(particles, memory, rng, stream);
  for (size_t i = 0; i < others_.size(); ++i) {
    others_[i]->Reseed(Rng(RestoredSeed(first().options().seed, i, stream)));
    others_[i]->RestartFrom(first());
  }
}

void RootParallelSearch::DropTrees() {
  Search::DropTrees();
  for (const auto& w : others_) w->DropTree();
}

int64_t RootParallelSearch::node_count() const {
  int64_t nodes = Search::node_count();
  for (const auto& w : others_) nodes += w->tree().belief_count();
  return nodes;
}

MemoryReport RootParallelSearch::Memory() const {
  MemoryReport report = Search::Memory();
  for (const auto& w : others_) report.Add(w->Memory());
  return report;
}

}  // namespace pomcpe
