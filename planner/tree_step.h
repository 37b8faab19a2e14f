// Copyright 2026 The pomcpe Authors.
//
// The pieces of one tree step that the single-thread search (Simulate,
// planner.cc) and the shared-tree search (SimulateShared, shared_tree.cc)
// both run, inline in each: they are most of a tree step, and a call per
// piece showed up in the profile. Internal to the planner.

#ifndef POMCPE_PLANNER_TREE_STEP_H_
#define POMCPE_PLANNER_TREE_STEP_H_

#include <algorithm>
#include <cstdint>
#include <limits>

#include "planner/entropy.h"
#include "planner/planner.h"

namespace pomcpe {

// Visit counts below this are looked up in planner.cc's tables.
inline constexpr int64_t kVisitTableSize = 4096;

inline int32_t Planner::FindChild(const ActionNode& a, int observation) const {
  for (int32_t c = a.first_child; c >= 0; c = beliefs_[c].next_sibling) {
    if (beliefs_[c].observation == observation) return c;
  }
  return -1;
}

inline double Planner::Reduction(const BeliefNode& b, const ActionNode& a,
                                 const ActionEntropy& x, double h) const {
  // n DH = n H(b) - sum_i n_i H(b_i), and the gate's margin times n is
  // z (m_b - 1) / 2, so the only division is by n (tabulated).
  const int64_t n = ChildParticles(a);
  const double n_dh = static_cast<double>(n) * h - x.sum_nh;
  if (options_.entropy_gate > 0) {
    const double n_bias =
        options_.entropy_gate * static_cast<double>(b.particles.distinct() - 1) / 2.0;
    if (options_.entropy_gate_hard) {
      return n_dh > n_bias ? n_dh * InverseOfCount(n) : 0.0;
    }
    return n_dh > n_bias ? (n_dh - n_bias) * InverseOfCount(n) : 0.0;
  }
  return n_dh * InverseOfCount(n);
}

inline int32_t Planner::AddToChild(int32_t an, const StepResult& step,
                                   uint64_t child_memory, bool* tree_full) {
  int32_t child = FindChild(actions_[an], step.observation);
  if (child < 0 && options_.max_nodes > 0 &&
      static_cast<int64_t>(beliefs_.size()) >= options_.max_nodes) {
    *tree_full = true;
    int32_t& unplaced = actions_[an].unplaced;
    if (unplaced < std::numeric_limits<int32_t>::max()) ++unplaced;
    return -1;
  }
  if (child < 0) {
    child = static_cast<int32_t>(beliefs_.size());
    beliefs_.push_back();
    BeliefNode& node = beliefs_.back();
    node.observation = step.observation;
    node.memory = child_memory;
    node.next_sibling = actions_[an].first_child;
    actions_[an].first_child = child;
  }
  ParticleCounts& particles = beliefs_[child].particles;
  if (entropy_) {
    action_entropy_[an].sum_nh += particles.AddTracked(step.next);
  } else {
    particles.Add(step.next, /*track_entropy=*/false);
  }
  return child;
}

inline double Planner::Shaping(int32_t child, double h, double* h_child) const {
  // Potential-based shaping with potential -w H: the step earns
  // w (H(b) - gamma H(child)), which rewards resolving uncertainty sooner and
  // telescopes along the path to w (H(root) - gamma^L H(leaf)).
  // Only shaping reads H along the path (a division per read): without it
  // the entropy is not computed here at all.
  *h_child = h;
  if (!shaping_) return 0.0;
  if (child >= 0 && beliefs_[child].particles.total() >= options_.k_threshold) {
    *h_child = beliefs_[child].particles.entropy();
  }
  return options_.shaping * (h - gamma_ * *h_child);
}

inline double Planner::BackUpEntropy(int32_t b, int32_t an, double below, double hb) {
  const ActionNode& action = actions_[an];
  ActionEntropy& stats = action_entropy_[an];
  stats.max_dh = std::max(stats.max_dh, below);
  double candidate = below;
  if (ChildParticles(action) >= options_.k_threshold) {
    candidate = std::max(candidate, Reduction(beliefs_[b], action, stats, hb));
  }
  return offer_per_level_ * candidate;
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_TREE_STEP_H_
