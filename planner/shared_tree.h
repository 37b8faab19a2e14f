// Copyright 2026 The pomcpe Authors.
//
// Tree parallelisation (planner/shared_tree.cc says how): the search of
// parallel_search = shared_tree, where search_threads threads grow the one
// tree of a TreeSearch under one lock. Internal to the planner
// (planner/search.h).

#ifndef POMCPE_PLANNER_SHARED_TREE_H_
#define POMCPE_PLANNER_SHARED_TREE_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "planner/results.h"
#include "planner/search.h"
#include "planner/tree_search.h"

namespace pomcpe {

class TreeLock;

class SharedTreeSearch final : public Search {
 public:
  // `tree` is the search the first thread runs; `threads` - 1 more threads
  // join it, each with a generator derived from the tree's seed.
  SharedTreeSearch(std::unique_ptr<TreeSearch> tree, int threads);

  PlanResult Plan(const Budget& budget) override;
  // The other threads take generators from RestoredSeed.
  void Restore(const ParticleCounts& particles, uint64_t memory, const Rng& rng,
               uint64_t stream) override;

 private:
  // What one thread of the search keeps of its own.
  struct SearchThread {
    explicit SearchThread(uint64_t seed) : rng(seed) {}
    Rng rng;
    int64_t simulations = 0;  // per Plan call, like the three below
    int64_t steps = 0;
    int max_depth = 0;
    bool tree_full = false;
    // The path of the simulation in flight: what its backup needs per level.
    struct Level {
      int32_t b, an;
      double reward_and_shaping;
      double hb;    // H(b) at the descent
      double loss;  // the return its virtual visit counted
    };
    std::vector<Level> path;
  };
  // The tree search's phases in a loop, descent then backup, so that the
  // model's steps and the leaf's evaluation between them run without the
  // lock. `leaves` is the tree's evaluator, `path` this thread's state of it.
  template <typename Evaluator>
  void Simulate(const Evaluator& leaves, typename Evaluator::Path& path, State s,
                SearchThread& thread, TreeLock& tree_lock);
  // Plan with the tree's evaluator as its own type.
  template <typename Evaluator>
  PlanResult PlanWith(const Evaluator& leaves, const Budget& budget);

  // The other threads (search_threads - 1), kept from one Plan to the next
  // so that their generators go on.
  std::vector<SearchThread> helpers_;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_SHARED_TREE_H_
