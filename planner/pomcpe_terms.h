// Copyright 2026 The pomcpe Authors.
//
// POMCPe's bookkeeping in one tree step: DH through the noise gate, the
// backup of maxDH and of the offer to the level above, and entropy shaping.
// Inline in the tree search's phases (TreeSearch::Attach and FinishBackUp,
// tree_search.cc), which the single-thread search and the shared-tree
// search both run: a call per piece showed up in the profile. Internal to
// the planner.

#ifndef POMCPE_PLANNER_POMCPE_TERMS_H_
#define POMCPE_PLANNER_POMCPE_TERMS_H_

#include <algorithm>
#include <cstdint>
#include <limits>

#include "planner/entropy.h"
#include "planner/search_tree.h"
#include "planner/tree_search.h"
#include "planner/visit_tables.h"

namespace pomcpe {

inline double TreeSearch::Reduction(const BeliefNode& b, const ActionNode& a,
                                 const ActionEntropy& x, double h) const {
  // n DH = n H(b) - sum_i n_i H(b_i), and the gate's margin times n is
  // z (m_b - 1) / 2, so the only division is by n (tabulated).
  const int64_t n = SearchTree::ChildParticles(a);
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

inline double TreeSearch::Shaping(int32_t child, double h, double* h_child) const {
  // Potential-based shaping with potential -w H: the step earns
  // w (H(b) - gamma H(child)), which rewards resolving uncertainty sooner and
  // telescopes along the path to w (H(root) - gamma^L H(leaf)).
  // Only shaping reads H along the path (a division per read): without it
  // the entropy is not computed here at all.
  *h_child = h;
  if (!shaping_) return 0.0;
  if (child >= 0 && tree_.belief(child).particles.total() >= options_.k_threshold) {
    *h_child = tree_.belief(child).particles.entropy();
  }
  return options_.shaping * (h - gamma_ * *h_child);
}

inline double TreeSearch::BackUpEntropy(int32_t b, int32_t an, double below, double hb) {
  const ActionNode& action = tree_.action(an);
  ActionEntropy& stats = tree_.entropy_of(an);
  stats.max_dh = std::max(stats.max_dh, below);
  double candidate = below;
  if (SearchTree::ChildParticles(action) >= options_.k_threshold) {
    candidate = std::max(candidate, Reduction(tree_.belief(b), action, stats, hb));
  }
  return offer_per_level_ * candidate;
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_POMCPE_TERMS_H_
