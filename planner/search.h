// Copyright 2026 The pomcpe Authors.
//
// The engines behind Planner (planner/planner.h), behind one interface, so
// that the facade owns one search and never asks which it is:
//
//   one tree      TreeSearch (planner/tree_search.h) on the caller's thread;
//   root trees    search_threads independent trees whose root statistics
//                 are merged (planner/root_parallel.h);
//   shared tree   search_threads threads growing one tree under one lock
//                 (planner/shared_tree.h).
//
// Every engine has a first tree: the only one, the first of the root trees,
// or the one the threads share. The belief, the real step's preparation, the
// checkpoint and the tree a person sees are the first tree's; what differs
// (how a Plan runs, how a real step and a restore reach the other trees,
// what the statistics and the memory add up to) each engine overrides.
//
// Internal to the planner. Not thread-safe; one caller at a time (an engine
// runs its own threads inside a call).

#ifndef POMCPE_PLANNER_SEARCH_H_
#define POMCPE_PLANNER_SEARCH_H_

#include <cstddef>
#include <cstdint>
#include <memory>

#include "absl/status/statusor.h"
#include "planner/belief_bound.h"
#include "planner/options.h"
#include "planner/particle_counts.h"
#include "planner/results.h"
#include "pomcpe/model.h"
#include "pomcpe/random.h"

namespace pomcpe {

class TreeSearch;

class Search {
 public:
  virtual ~Search();

  Search(const Search&) = delete;
  Search& operator=(const Search&) = delete;

  // Simulations from the root until the budget is spent; the budget is
  // valid and the episode not over (Planner::Plan checks both).
  virtual PlanResult Plan(const Budget& budget) = 0;
  // Applies a step the first tree prepared (PrepareAdvance below).
  virtual void CommitAdvance(PendingAdvance pending);
  // Drops every tree and continues from `particles` (valid for the model)
  // and `memory`: the first tree with generator `rng`, any other tree or
  // thread with a generator from RestoredSeed(seed, i, stream).
  virtual void Restore(const ParticleCounts& particles, uint64_t memory, const Rng& rng,
                       uint64_t stream);
  // Drops every tree and keeps each root's belief and generator: after a
  // Plan that a model's exception stopped part-way. Calls no model.
  virtual void DropTrees();
  // The root's action statistics and recommendation, over every tree.
  virtual PlanResult Statistics() const;
  virtual MemoryReport Memory() const;
  // Belief nodes, over every tree.
  virtual int64_t node_count() const;

  // The first tree's.
  absl::StatusOr<PendingAdvance> PrepareAdvance(int action, const Observation& observation) const;
  RootCheckpoint Checkpoint() const;
  BeliefSummary Belief(int top_k) const;
  TreeView Tree(const TreeQuery& query) const;
  bool terminal() const;
  int64_t root_visits() const;
  const TreeSearch& first() const { return *first_; }

 protected:
  explicit Search(std::unique_ptr<TreeSearch> first);
  TreeSearch& mutable_first() { return *first_; }

 private:
  std::unique_ptr<TreeSearch> first_;
};

// The engine `options` ask for (resolved and validated, Planner::Create):
// one tree with search_threads = 1, else root trees or a shared tree as
// options.parallel_search says. With root trees options.max_nodes is each
// tree's share. `bound` (may be null) values the leaves of every tree
// (planner/leaf_evaluator.h).
std::unique_ptr<Search> MakeSearch(const std::shared_ptr<const Model>& model,
                                   const PlannerOptions& options,
                                   const std::shared_ptr<const BeliefBound>& bound);

// The seed of another tree or thread `helper` (0 for the second) of a
// search restored from a checkpoint: distinct from the seeds the search was
// made with (DeriveSeed(seed, helper + 1)), and from one restore's `stream`
// to the next.
uint64_t RestoredSeed(uint64_t seed, size_t helper, uint64_t stream);

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_SEARCH_H_
