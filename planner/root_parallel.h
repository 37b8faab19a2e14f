// Copyright 2026 The pomcpe Authors.
//
// Root parallelisation (planner/root_parallel.cc says how): the search of
// parallel_search = root_trees with search_threads > 1, search_threads
// independent trees whose root statistics are merged. The first tree is the
// Planner's own; this class owns the others, each a TreeSearch with its own
// particles, generator and share of the node limit. Internal to the
// planner: Planner hands its calls here when it was created with it.

#ifndef POMCPE_PLANNER_ROOT_PARALLEL_H_
#define POMCPE_PLANNER_ROOT_PARALLEL_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "planner/planner.h"
#include "planner/tree_search.h"

namespace pomcpe {

class RootParallelSearch {
 public:
  // `first` is the first tree; `trees` - 1 more are made from `options`
  // with one thread each and seeds derived from options.seed.
  RootParallelSearch(TreeSearch& first, const std::shared_ptr<const Model>& model,
                     const PlannerOptions& options, int trees);

  // Every tree searches in its own thread; the root statistics are merged.
  PlanResult Plan(const Budget& budget);
  // The first tree's statistics `first` merged with the others'.
  PlanResult Statistics(const PlanResult& first) const;
  // Every tree takes the real step: the first commits `first_step` on this
  // thread while each other tree advances in its own, so that a step costs
  // the wall time of one tree's root compaction rather than of all of them.
  // A tree whose own particles cannot explain the step restarts from the
  // first tree's new root.
  void Advance(PendingAdvance first_step);
  // The other trees restart from `particles`, tree i + 1 with a generator
  // seeded seeds[i].
  void Restore(const ParticleCounts& particles, uint64_t memory,
               const std::vector<uint64_t>& seeds);
  size_t others() const { return workers_.size(); }
  int64_t node_count() const;
  // Adds the other trees' storage to `report`.
  void AddMemory(Planner::MemoryReport* report) const;

 private:
  // Root statistics of several trees as one: visits add up, Q, DH and maxDH
  // are visit-weighted means; the first tree's root entropy decides ties
  // of the recommendation rule that needs it.
  PlanResult Merge(const std::vector<PlanResult>& parts) const;

  TreeSearch& first_;
  std::vector<std::unique_ptr<TreeSearch>> workers_;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_ROOT_PARALLEL_H_
