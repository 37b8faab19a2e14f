// Copyright 2026 The pomcpe Authors.
//
// Root parallelisation (planner/root_parallel.cc says how): the search of
// parallel_search = root_trees with search_threads > 1, search_threads
// independent trees whose root statistics are merged. Each tree is a
// TreeSearch with its own particles, generator and share of the node
// limit. Internal to the planner (planner/search.h).

#ifndef POMCPE_PLANNER_ROOT_PARALLEL_H_
#define POMCPE_PLANNER_ROOT_PARALLEL_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "planner/belief_bound.h"
#include "planner/options.h"
#include "planner/results.h"
#include "planner/search.h"
#include "planner/tree_search.h"

namespace pomcpe {

class RootParallelSearch final : public Search {
 public:
  // `trees` trees made from `options` (max_nodes each tree's share), the
  // first seeded options.seed, the others with seeds derived from it.
  RootParallelSearch(const std::shared_ptr<const Model>& model, const PlannerOptions& options,
                     const std::shared_ptr<const BeliefBound>& bound, int trees);

  // Every tree searches in its own thread; the root statistics are merged.
  PlanResult Plan(const Budget& budget) override;
  // Every tree takes the real step: the first commits `pending` on this
  // thread while each other tree advances in its own, so that a step costs
  // the wall time of one tree's root compaction rather than of all of them.
  // A tree whose own particles cannot explain the step restarts from the
  // first tree's new root.
  void CommitAdvance(PendingAdvance pending) override;
  void Restore(const ParticleCounts& particles, uint64_t memory, const Rng& rng,
               uint64_t stream) override;
  void DropTrees() override;
  PlanResult Statistics() const override;
  MemoryReport Memory() const override;
  int64_t node_count() const override;

 private:
  // Root statistics of several trees as one: visits add up, Q, DH and maxDH
  // are visit-weighted means; the first tree's root entropy decides ties
  // of the recommendation rule that needs it.
  PlanResult Merge(const std::vector<PlanResult>& parts) const;

  // The trees besides the first.
  std::vector<std::unique_ptr<TreeSearch>> others_;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_ROOT_PARALLEL_H_
