// Copyright 2026 The pomcpe Authors.

#include "planner/search_tree.h"

#include <algorithm>
#include <utility>

namespace pomcpe {
namespace {

// The action arrays' block size: one node's actions are appended as one
// contiguous run, which must fit in a block.
int ActionBlockLog2(int num_actions) {
  int log2 = 10;
  while ((1 << log2) < num_actions) ++log2;
  return log2;
}

}  // namespace

SearchTree::SearchTree(int num_actions, bool entropy, bool widened, int observation_dimensions)
    : num_actions_(num_actions),
      entropy_(entropy),
      widened_(widened),
      observation_dimensions_(observation_dimensions),
      actions_(ActionBlockLog2(num_actions)),
      action_entropy_(ActionBlockLog2(num_actions)) {
  beliefs_.push_back();
  if (widened_) weighted_.emplace_back();
}

int32_t SearchTree::AddWidenedChild(int32_t an, int observation, const double* values,
                                    uint64_t memory, int64_t max_nodes, bool* tree_full) {
  if (max_nodes > 0 && belief_count() >= max_nodes) {
    *tree_full = true;
    CountUnplaced(an);
    return -1;
  }
  const int32_t child = static_cast<int32_t>(beliefs_.size());
  beliefs_.push_back();
  weighted_.emplace_back();
  BeliefNode& node = beliefs_.back();
  if (observation_dimensions_ > 0) {
    const size_t d = static_cast<size_t>(observation_dimensions_);
    node.observation = static_cast<int32_t>(observation_values_.size() / d);
    observation_values_.insert(observation_values_.end(), values, values + d);
  } else {
    node.observation = observation;
  }
  node.memory = memory;
  node.next_sibling = action(an).first_child;
  action(an).first_child = child;
  return child;
}

void SearchTree::Expand(int32_t b) {
  const size_t n = static_cast<size_t>(num_actions_);
  int32_t first;
  if (!free_runs_.empty()) {
    first = free_runs_.back();
    free_runs_.pop_back();
    ActionNode* run = &actions_[static_cast<size_t>(first)];
    std::fill(run, run + n, ActionNode());
    if (entropy_) {
      ActionEntropy* x = &action_entropy_[static_cast<size_t>(first)];
      std::fill(x, x + n, ActionEntropy());
    }
  } else {
    // Both arrays grow by the same runs, so their indices stay aligned.
    first = static_cast<int32_t>(actions_.append(n));
    if (entropy_) action_entropy_.append(n);
    ++action_runs_;
  }
  beliefs_[static_cast<size_t>(b)].first_action = first;
}

void SearchTree::Clear() {
  beliefs_.clear();
  actions_.clear();
  action_entropy_.clear();
  action_runs_ = 0;
  free_runs_.clear();
  beliefs_.push_back();
  weighted_.clear();
  observation_values_.clear();
  if (widened_) weighted_.emplace_back();
}

void SearchTree::SetRoot(int32_t child, ParticleCounts particles, uint64_t memory) {
  if (!(child == 0 && beliefs_.size() == 1 && actions_.empty())) {
    // Copy the kept belief nodes into the spare array, breadth first, and
    // point their actions at the copies. A node moved out of beliefs_ gets
    // first_action = -1 there, so that what still holds a run afterwards is
    // exactly the discarded nodes.
    NodeArena<BeliefNode>& beliefs = spare_beliefs_;
    beliefs.clear();
    beliefs.push_back(std::move(beliefs_[static_cast<size_t>(child)]));
    beliefs_[static_cast<size_t>(child)].first_action = -1;
    // The new root has no siblings. Every other node's next_sibling is set
    // when it joins its parent's new child list, below, and must not be
    // reset when the node comes up for copying: each action would keep one
    // child and orphan the rest of the subtree.
    beliefs[0].next_sibling = -1;
    for (size_t next = 0; next < beliefs.size(); ++next) {
      const int32_t first_action = beliefs[next].first_action;
      if (first_action < 0) continue;
      // One run is contiguous (NodeArena::append).
      ActionNode* run = &actions_[static_cast<size_t>(first_action)];
      for (int i = 0; i < num_actions_; ++i) {
        int32_t new_first = -1;
        for (int32_t c = run[i].first_child; c >= 0;) {
          BeliefNode& old = beliefs_[static_cast<size_t>(c)];
          const int32_t sibling = old.next_sibling;
          beliefs.push_back(std::move(old));
          old.first_action = -1;
          beliefs.back().next_sibling = new_first;
          new_first = static_cast<int32_t>(beliefs.size() - 1);
          c = sibling;
        }
        run[i].first_child = new_first;
      }
    }
    for (size_t i = 0; i < beliefs_.size(); ++i) {
      const int32_t first_action = beliefs_[i].first_action;
      if (first_action >= 0) free_runs_.push_back(first_action);
    }
    beliefs_.swap(beliefs);
    // The discarded belief nodes' particles are freed here; the array's
    // blocks stay for the next Advance.
    spare_beliefs_.clear();
  }
  root_ = 0;
  BeliefNode& root = beliefs_[0];
  root.particles = std::move(particles);
  root.particles.RecomputeEntropy();
  root.memory = memory;
  root.observation = -1;
  if (root.first_action < 0) Expand(0);
  // The root's entropy was just recomputed; recompute its actions' sums too,
  // so that DH at the root is exact.
  for (int i = 0; entropy_ && i < num_actions_; ++i) {
    ActionEntropy& a = action_entropy_[beliefs_[0].first_action + i];
    a.sum_nh = 0;
    const int32_t first_child = actions_[beliefs_[0].first_action + i].first_child;
    for (int32_t c = first_child; c >= 0; c = beliefs_[c].next_sibling) {
      a.sum_nh += beliefs_[c].particles.nh();
    }
  }
}

SearchTree::Storage SearchTree::Measure() const {
  Storage s;
  s.belief_nodes = belief_count();
  s.action_nodes = action_count();
  s.action_storage_bytes = actions_.capacity() * sizeof(ActionNode) +
                           action_entropy_.capacity() * sizeof(ActionEntropy);
  s.node_storage_bytes =
      (beliefs_.capacity() + spare_beliefs_.capacity()) * sizeof(BeliefNode) +
      s.action_storage_bytes;
  for (size_t i = 0; i < beliefs_.size(); ++i) {
    s.stored_particles += beliefs_[i].particles.total();
    s.particle_heap_bytes += beliefs_[i].particles.HeapBytes();
  }
  for (const WeightedBelief& w : weighted_) {
    s.stored_particles += w.size();
    s.particle_heap_bytes += w.heap_bytes();
  }
  s.particle_heap_bytes += observation_values_.capacity() * sizeof(double);
  return s;
}

}  // namespace pomcpe
