// Copyright 2026 The pomcpe Authors.
//
// The search tree's storage, for the search in planner/planner.h: belief
// nodes b (one per action-observation history from the root) and, under
// each expanded b, one contiguous run of num_actions action nodes (b, a).
// The children of (b, a) are the belief nodes of the observations seen
// after a, in a singly linked list through next_sibling. Nodes live in
// arrays (planner/node_arena.h) and name each other by index, which keeps a
// node small and the tree cheap to walk.
//
// When a real step makes a child the root, SetRoot copies the kept belief
// nodes, breadth first, into a second array and swaps the two, so the live
// belief nodes stay compact and the discarded ones (and their particles)
// are freed at once. The action nodes stay where they are: only their
// child links are rewritten, and the runs of the discarded nodes go on a
// free list that Expand takes from before it grows the arrays. A big tree's
// action nodes are most of its bytes (num_actions of them per expanded
// node), so an Advance neither copies them nor keeps a second array of them.
//
// POMCPe's statistics of an action node live in a parallel array with the
// same indices, which a tree without them (POMCP) never allocates.
//
// A widened tree (observation progressive widening, planner/planner.h)
// keeps, beside each belief node, its belief as weighted particles
// (planner/weighted_belief.h) instead of the node's particle multiset, and
// for a model with vector observations each child's observation values. A
// real step never keeps a widened subtree (no real observation is one the
// tree holds), so its nodes are never compacted: only Clear drops them.
//
// Internal to the planner. Not thread-safe: the shared-tree search holds its
// lock around every access (planner/shared_tree.cc).

#ifndef POMCPE_PLANNER_SEARCH_TREE_H_
#define POMCPE_PLANNER_SEARCH_TREE_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "planner/node_arena.h"
#include "planner/particle_counts.h"
#include "planner/weighted_belief.h"
#include "pomcpe/model.h"

namespace pomcpe {

class SearchTree {
 public:
  // The fields every selection reads, kept to 32 bytes so that the action
  // nodes of one belief node share as few cache lines as possible.
  struct ActionNode {
    double q = 0;
    // 1 / sqrt(visits), set on each visit: the UCB1 term is then
    // c sqrt(log N(b)) * explore, one square root per selection instead of
    // one per action.
    double explore = 0;
    int64_t visits = 0;
    int32_t first_child = -1;
    // Visits whose particle found no child to join (the node limit stopped
    // the tree), so that n_a = sum_i n_i = visits - unplaced without an
    // 8-byte count of its own (this field fills the record's padding).
    // Saturates: past 2^31 such visits n_a is off by the excess, a relative
    // error below 2^-31 of the visits that did count.
    int32_t unplaced = 0;
  };
  // POMCPe's statistics of an action node. 16 bytes: every selection reads
  // one per action, and the cache misses on this array were most of
  // POMCPe's extra selection time; n_a comes from ActionNode
  // (ChildParticles).
  struct ActionEntropy {
    double sum_nh = 0;  // sum_i n_i H(b_i) over the children
    double max_dh = 0;
  };
  struct BeliefNode {
    ParticleCounts particles;
    int64_t visits = 0;
    int32_t first_action = -1;  // -1 for a leaf
    int32_t next_sibling = -1;
    int32_t observation = -1;
    uint64_t memory = 0;  // the model's rollout memory at this history
  };

  // A tree of one unexpanded root node without particles; `entropy` keeps
  // POMCPe's statistics. `widened`: the tree widens observations, whose
  // vectors are `observation_dimensions` long (0: indexed observations).
  SearchTree(int num_actions, bool entropy, bool widened = false,
             int observation_dimensions = 0);

  int num_actions() const { return num_actions_; }
  bool entropy() const { return entropy_; }
  int32_t root() const { return root_; }
  int64_t belief_count() const { return static_cast<int64_t>(beliefs_.size()); }
  // The action nodes of expanded belief nodes (not those on the free list).
  int64_t action_count() const {
    return (action_runs_ - static_cast<int64_t>(free_runs_.size())) * num_actions_;
  }

  BeliefNode& belief(int32_t b) { return beliefs_[static_cast<size_t>(b)]; }
  const BeliefNode& belief(int32_t b) const { return beliefs_[static_cast<size_t>(b)]; }
  // An expanded node's actions are contiguous: &action(first_action) + i is
  // its action i.
  ActionNode& action(int32_t an) { return actions_[static_cast<size_t>(an)]; }
  const ActionNode& action(int32_t an) const { return actions_[static_cast<size_t>(an)]; }
  // Only when entropy().
  ActionEntropy& entropy_of(int32_t an) { return action_entropy_[static_cast<size_t>(an)]; }
  const ActionEntropy& entropy_of(int32_t an) const {
    return action_entropy_[static_cast<size_t>(an)];
  }

  // n_a: the particles in the children of (b, a).
  static int64_t ChildParticles(const ActionNode& a) { return a.visits - a.unplaced; }

  // Gives leaf b its action nodes, all at their defaults: a run from the
  // free list, or a new one.
  void Expand(int32_t b);
  // The child of `a` for `observation`, or -1.
  int32_t FindChild(const ActionNode& a, int observation) const {
    for (int32_t c = a.first_child; c >= 0; c = belief(c).next_sibling) {
      if (belief(c).observation == observation) return c;
    }
    return -1;
  }
  // The child of action node `an` for step's observation, created if new
  // and the tree holds fewer than `max_nodes` belief nodes (0: no limit);
  // else -1, *tree_full is set and the visit is counted as unplaced.
  // step.next joins the child's particles (and POMCPe's sum).
  int32_t AddToChild(int32_t an, const StepResult& step, uint64_t child_memory,
                     int64_t max_nodes, bool* tree_full);

  // Widened trees only. The children of an action node.
  int ChildCount(const ActionNode& a) const {
    int n = 0;
    for (int32_t c = a.first_child; c >= 0; c = belief(c).next_sibling) ++n;
    return n;
  }
  // A new child of `an` for an indexed observation, or for the vector
  // `values` (observation_dimensions() of them; then `observation` is
  // ignored), with rollout memory `memory`; -1, *tree_full set and the
  // visit counted as unplaced, when the tree holds `max_nodes` belief nodes
  // (0: no limit).
  int32_t AddWidenedChild(int32_t an, int observation, const double* values, uint64_t memory,
                          int64_t max_nodes, bool* tree_full);
  WeightedBelief& weighted(int32_t b) { return weighted_[static_cast<size_t>(b)]; }
  const WeightedBelief& weighted(int32_t b) const { return weighted_[static_cast<size_t>(b)]; }
  // The observation values of a widened child of a model with vector
  // observations.
  const double* observation_values(const BeliefNode& child) const {
    return &observation_values_[static_cast<size_t>(child.observation) *
                                static_cast<size_t>(observation_dimensions_)];
  }
  bool widened() const { return widened_; }
  int observation_dimensions() const { return observation_dimensions_; }

  // Makes `child` the root, keeping its subtree and freeing the rest; the
  // root takes `particles` and `memory`, is expanded if it was a leaf, and
  // its entropy and its actions' sums are recomputed so that DH at the root
  // is exact. Belief node indices change (the root becomes 0); action node
  // indices do not.
  void SetRoot(int32_t child, ParticleCounts particles, uint64_t memory);
  // Drops every node but a new root, which SetRoot(0, ...) then fills.
  void Clear();

  // Storage: nodes, and the arrays' capacity (live, free and spare).
  struct Storage {
    int64_t belief_nodes = 0;
    int64_t action_nodes = 0;
    size_t node_storage_bytes = 0;
    size_t action_storage_bytes = 0;  // the action nodes' part of it
    int64_t stored_particles = 0;  // particles held by all belief nodes
    size_t particle_heap_bytes = 0;
  };
  Storage Measure() const;

 private:
  // Counts a visit of `an` whose particle found no child (the node limit).
  void CountUnplaced(int32_t an) {
    int32_t& unplaced = action(an).unplaced;
    if (unplaced < std::numeric_limits<int32_t>::max()) ++unplaced;
  }

  int num_actions_;
  bool entropy_;
  bool widened_;
  int observation_dimensions_;
  // Widened trees: indexed as beliefs_, and the children's observation
  // vectors, child.observation being the vector's number.
  std::vector<WeightedBelief> weighted_;
  std::vector<double> observation_values_;
  int32_t root_ = 0;
  NodeArena<BeliefNode> beliefs_;
  NodeArena<ActionNode> actions_;
  // Indexed as actions_ and grown with it, so a run is at the same index in
  // both. Empty without entropy_.
  NodeArena<ActionEntropy> action_entropy_;
  // Runs of num_actions action nodes ever appended since the last Clear,
  // and the first index of each run no belief node holds.
  int64_t action_runs_ = 0;
  std::vector<int32_t> free_runs_;
  // The array SetRoot compacts the kept belief nodes into; swapped with the
  // live one, so its blocks are reused from one Advance to the next.
  NodeArena<BeliefNode> spare_beliefs_;
};

inline int32_t SearchTree::AddToChild(int32_t an, const StepResult& step, uint64_t child_memory,
                                      int64_t max_nodes, bool* tree_full) {
  int32_t child = FindChild(action(an), step.observation);
  if (child < 0 && max_nodes > 0 && belief_count() >= max_nodes) {
    *tree_full = true;
    CountUnplaced(an);
    return -1;
  }
  if (child < 0) {
    child = static_cast<int32_t>(beliefs_.size());
    beliefs_.push_back();
    BeliefNode& node = beliefs_.back();
    node.observation = step.observation;
    node.memory = child_memory;
    node.next_sibling = action(an).first_child;
    action(an).first_child = child;
  }
  ParticleCounts& particles = belief(child).particles;
  if (entropy_) {
    entropy_of(an).sum_nh += particles.AddTracked(step.next);
  } else {
    particles.Add(step.next, /*track_entropy=*/false);
  }
  return child;
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_SEARCH_TREE_H_
