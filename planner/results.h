// Copyright 2026 The pomcpe Authors.
//
// What a search reports and what it keeps between calls: the statistics of
// a Plan, the root belief's summary, a checkpoint without the tree, a real
// step worked out but not applied, and the views of the tree and of its
// memory for a person to look at.
//
// Plain records, below every part of the planner: the facade
// (planner/planner.h) and the engines behind it (planner/search.h) both
// speak them, so no engine needs the facade's header.

#ifndef POMCPE_PLANNER_RESULTS_H_
#define POMCPE_PLANNER_RESULTS_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "planner/particle_counts.h"
#include "pomcpe/model.h"
#include "pomcpe/random.h"

namespace pomcpe {

struct ActionStats {
  int action;
  int64_t visits;
  double q;       // mean discounted return; 0 when not visited
  double dh;      // one-step entropy reduction DH(b, a) (0 for POMCP)
  double max_dh;  // largest reduction offered from below
};

struct PlanResult {
  int best_action = -1;
  std::vector<ActionStats> actions;  // one per model action, by index
  int64_t simulations = 0;           // run by this call
  absl::Duration elapsed;            // wall time of this call
  int64_t nodes = 0;                 // belief nodes in the tree after the call
  int max_depth = 0;                 // deepest tree level a simulation reached
  int64_t model_steps = 0;           // generative-model calls of this call
  bool tree_full = false;            // max_nodes stopped the tree growing
  bool stopped_early = false;        // cancel or deadline ended the search
};

struct BeliefSummary {
  double entropy = 0;       // of the root's particle multiset, natural log
  int64_t particles = 0;
  int64_t distinct_states = 0;
  struct Entry {
    uint64_t state;
    std::string name;
    double probability;
  };
  std::vector<Entry> top;  // most probable first
};

// The summary of `particles`, whose entropy is `entropy`: its `top_k` most
// probable states (ties in the particles' order) named by `model`. Throws
// what model.StateToString throws.
BeliefSummary SummarizeBelief(const Model& model, const ParticleCounts& particles, double entropy,
                              int top_k);

// An observation as people read it: its name, or a vector's values as
// "(v1, v2, ...)" with six significant digits.
std::string ObservationText(const Model& model, const Observation& observation);

// What a planner's state is without its search tree: the root's particles,
// the model's rollout memory at the root, and the generator. A session
// store keeps this; Planner::Restore turns it back into a planner whose next
// search is the one the original would make after DiscardTree.
struct RootCheckpoint {
  std::vector<ParticleCounts::Entry> particles;  // distinct states, in insertion order
  uint64_t memory = 0;
  Rng::State rng{};
};

// The checkpoint of a root holding `particles` and `memory`, drawing next
// from `rng`.
RootCheckpoint CheckpointOf(const ParticleCounts& particles, uint64_t memory, const Rng& rng);

// A real step worked out but not yet applied (Planner::PrepareAdvance): the
// new root's particles and generator. Valid until the planner next changes.
struct PendingAdvance {
  int action = -1;
  Observation observation;
  int32_t child = -1;  // the kept subtree's root, or -1: the tree had no such child
  ParticleCounts particles;
  uint64_t memory = 0;
  Rng rng{0};
  bool terminal = false;  // every new particle is terminal: the episode ends
  // The non-terminal particles, flat, found while preparing, so that
  // committing needs no call into the model.
  std::vector<State> live;

  RootCheckpoint Checkpoint() const;
  // The summary of the root this step makes (Planner::Belief after the
  // commit, the same to the bit). Throws what model.StateToString throws.
  BeliefSummary Summary(const Model& model, int top_k) const;
};

// Which part of the tree Planner::Tree shows: breadth first from the root,
// belief nodes and their action nodes down to `max_depth` action levels (1:
// the root and its actions; 2: also the beliefs those lead to and their
// actions), skipping nodes with fewer than `min_visits` visits, at most
// `max_nodes` nodes (so that it is cheap on a tree of millions).
struct TreeQuery {
  int max_depth = 2;
  int64_t min_visits = 0;
  int max_nodes = 200;
};

struct TreeNode {
  int32_t parent = -1;  // index in TreeView::nodes; -1 for the root
  bool belief = true;   // a belief node, else an action node
  // The action of an action node, the observation that leads to a belief
  // node (-1 for the root).
  int index = -1;
  int depth = 0;  // action levels above the node
  int64_t visits = 0;
  // Action nodes: Q, POMCPe's DH and maxDH, and the entropy term the
  // selection adds to Q's UCB1 score (0 for POMCP).
  double q = 0, dh = 0, max_dh = 0, entropy_term = 0;
  // Belief nodes: particles and the entropy of their distribution.
  int64_t particles = 0;
  double belief_entropy = 0;
  // Belief nodes of a widened tree below the root: `particles` are
  // weighted, worth `effective_particles` unweighted ones, and for a model
  // with vector observations the child's observation is these values
  // (`index` is then -1).
  bool widened = false;
  double effective_particles = 0;
  std::vector<double> observation_values;
};

struct TreeView {
  std::vector<TreeNode> nodes;
  bool truncated = false;  // max_nodes stopped it before max_depth did
  int64_t tree_nodes = 0;  // belief nodes in the whole tree
};

// Where a search's bytes are. Node storage counts the arenas' capacity (live
// nodes, freed action runs awaiting reuse, and the spare belief array);
// particle storage counts each live node's heap.
struct MemoryReport {
  int64_t belief_nodes = 0;
  int64_t action_nodes = 0;
  size_t belief_node_bytes = 0;  // sizeof one belief node, inline counts included
  size_t action_node_bytes = 0;  // sizeof one action node, POMCPe's statistics included
  size_t node_storage_bytes = 0;
  int64_t stored_particles = 0;  // particles held by all belief nodes
  size_t particle_heap_bytes = 0;
  size_t root_sample_bytes = 0;

  // Adds another tree's counts (a search of several trees reports their sum;
  // the per-node sizes are the same in every tree).
  void Add(const MemoryReport& other);
};

// For tests: one child of a root action, as the tree holds it.
struct RootChild {
  int observation;
  int64_t visits;
  const ParticleCounts* particles;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_RESULTS_H_
