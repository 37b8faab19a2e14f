// Copyright 2026 The pomcpe Authors.
//
// Tree parallelisation (planner/shared_tree.cc says how): the search of
// parallel_search = shared_tree, where search_threads threads grow the one
// tree of a TreeSearch under one lock. Internal to the planner:
// Planner::Plan hands its budget here when the planner was created with it.

#ifndef POMCPE_PLANNER_SHARED_TREE_H_
#define POMCPE_PLANNER_SHARED_TREE_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "planner/planner.h"
#include "planner/tree_search.h"

namespace pomcpe {

class TreeLock;

class SharedTreeSearch {
 public:
  // `tree` is the search the first thread runs; `threads` - 1 more threads
  // join it, each with a generator derived from its seed.
  SharedTreeSearch(TreeSearch& tree, int threads);

  PlanResult Plan(const Budget& budget);
  // The threads besides the planner's own, and a new generator for one of
  // them (after a restore from a checkpoint, planner/checkpoint.cc).
  size_t helpers() const { return helpers_.size(); }
  void Reseed(size_t helper, uint64_t seed) { helpers_[helper].rng = Rng(seed); }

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
    TreeSearch::PathBeliefs beliefs;  // with a belief bound
  };
  // TreeSearch::Simulate's phases in a loop, descent then backup, so that
  // the model's steps and the rollout between them run without the lock.
  void Simulate(State s, SearchThread& thread, TreeLock& tree_lock);

  TreeSearch& tree_;
  // The other threads (search_threads - 1), kept from one Plan to the next
  // so that their generators go on.
  std::vector<SearchThread> helpers_;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_SHARED_TREE_H_
