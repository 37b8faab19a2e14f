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
#include <thread>
#include <utility>
#include <vector>

#include "planner/tree_search.h"

namespace pomcpe {

RootParallelSearch::RootParallelSearch(TreeSearch& first, const std::shared_ptr<const Model>& model,
                                       const PlannerOptions& options, int trees)
    : first_(first) {
  for (int i = 1; i < trees; ++i) {
    PlannerOptions w = options;
    w.search_threads = 1;
    w.seed = DeriveSeed(options.seed, static_cast<uint64_t>(i));
    workers_.push_back(std::make_unique<TreeSearch>(model, w, first.bound()));
  }
}

PlanResult RootParallelSearch::Plan(const Budget& budget) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  // This thread polls the caller's hooks (should_stop may block or take
  // locks: it is not for other threads) and stops the others when it stops.
  std::atomic<bool> stop{false};
  Budget mine = budget;
  Budget theirs = budget;
  theirs.should_stop = nullptr;
  theirs.cancel = &stop;
  const int64_t trees = static_cast<int64_t>(workers_.size()) + 1;
  if (budget.simulations > 0) {
    mine.simulations = theirs.simulations = (budget.simulations + trees - 1) / trees;
  }
  std::vector<PlanResult> parts(workers_.size() + 1);
  std::vector<bool> searched(workers_.size(), false);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < workers_.size(); ++i) {
    if (workers_[i]->terminal()) continue;
    searched[i] = true;
    threads.emplace_back([this, i, &theirs, &parts] {
      parts[i + 1] = workers_[i]->Plan(theirs);
    });
  }
  parts[0] = first_.Plan(mine);
  // A tree that ran its share of a simulation budget leaves the others to
  // finish theirs (so that the result depends on the seed only); one that
  // stopped for time or a cancellation stops them too.
  const bool ran_its_share = mine.simulations > 0 && parts[0].simulations >= mine.simulations;
  if (!ran_its_share) stop.store(true, std::memory_order_relaxed);
  for (std::thread& t : threads) t.join();
  std::vector<PlanResult> done = {parts[0]};
  for (size_t i = 0; i < workers_.size(); ++i) {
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
  out.best_action = first_.Recommend(out.actions);
  return out;
}

void RootParallelSearch::Advance(PendingAdvance first_step) {
  const int action = first_step.action;
  const int observation = first_step.observation;
  // One flag per tree, written by that tree's thread only and read after
  // the join.
  std::vector<char> lost(workers_.size(), 0);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < workers_.size(); ++i) {
    TreeSearch* worker = workers_[i].get();
    char* lost_i = &lost[i];
    threads.emplace_back([worker, lost_i, action, observation] {
      *lost_i = worker->Advance(action, observation).ok() ? 0 : 1;
    });
  }
  first_.Commit(std::move(first_step));
  for (std::thread& t : threads) t.join();
  // A failed Advance changes nothing, so restarting after it is the same as
  // restarting instead of it.
  const SearchTree::BeliefNode& root = first_.root();
  for (size_t i = 0; i < workers_.size(); ++i) {
    if (lost[i]) workers_[i]->Restart(root.particles, root.memory);
  }
}

PlanResult RootParallelSearch::Statistics(const PlanResult& first) const {
  std::vector<PlanResult> parts = {first};
  for (const auto& w : workers_) parts.push_back(w->Statistics());
  return Merge(parts);
}

void RootParallelSearch::Restore(const ParticleCounts& particles, uint64_t memory,
                                 const std::vector<uint64_t>& seeds) {
  for (size_t i = 0; i < workers_.size(); ++i) {
    workers_[i]->Reseed(Rng(seeds[i]));
    workers_[i]->Restart(particles, memory);
  }
}

int64_t RootParallelSearch::node_count() const {
  int64_t nodes = 0;
  for (const auto& w : workers_) nodes += w->tree().belief_count();
  return nodes;
}

void RootParallelSearch::AddMemory(Planner::MemoryReport* r) const {
  for (const auto& w : workers_) {
    const Planner::MemoryReport m = w->Memory();
    r->belief_nodes += m.belief_nodes;
    r->action_nodes += m.action_nodes;
    r->node_storage_bytes += m.node_storage_bytes;
    r->stored_particles += m.stored_particles;
    r->particle_heap_bytes += m.particle_heap_bytes;
    r->root_sample_bytes += m.root_sample_bytes;
  }
}

}  // namespace pomcpe
