// Copyright 2026 The pomcpe Authors.
//
// TreeSearch::Tree (Planner::Tree): the top of the tree as plain records,
// for GetTree.

#include <algorithm>
#include <cmath>
#include <deque>
#include <utility>

#include "planner/pomcpe_terms.h"
#include "planner/tree_search.h"

namespace pomcpe {

TreeView TreeSearch::Tree(const TreeQuery& query) const {
  TreeView view;
  view.tree_nodes = tree_.belief_count();
  // Belief nodes to expand, with their index in view.nodes.
  std::deque<std::pair<int32_t, int32_t>> queue;
  auto add = [&](const TreeNode& node) -> int32_t {
    if (static_cast<int>(view.nodes.size()) >= query.max_nodes) {
      view.truncated = true;
      return -1;
    }
    view.nodes.push_back(node);
    return static_cast<int32_t>(view.nodes.size()) - 1;
  };
  auto belief_record = [&](int32_t b, int32_t parent, int depth) {
    const BeliefNode& node = tree_.belief(b);
    TreeNode out;
    out.parent = parent;
    out.belief = true;
    out.index = node.observation;
    out.depth = depth;
    out.visits = node.visits;
    out.particles = node.particles.total();
    out.belief_entropy = node.particles.entropy();
    if (widened_ && b != tree_.root()) {
      const WeightedBelief& weighted = tree_.weighted(b);
      out.widened = true;
      out.particles = weighted.size();
      out.effective_particles = weighted.effective_size();
      if (observation_dimensions_ > 0) {
        const double* values = tree_.observation_values(node);
        out.observation_values.assign(values, values + observation_dimensions_);
        out.index = -1;
      }
    }
    return out;
  };
  const int32_t root = add(belief_record(tree_.root(), -1, 0));
  if (root < 0) return view;
  view.nodes[root].index = -1;
  queue.emplace_back(tree_.root(), root);
  while (!queue.empty()) {
    const auto [b, at] = queue.front();
    queue.pop_front();
    const BeliefNode& node = tree_.belief(b);
    const int depth = view.nodes[at].depth;
    if (node.first_action < 0 || depth >= query.max_depth) continue;
    const double h = node.particles.entropy();
    const double sqrt_log_n =
        std::sqrt(std::log(static_cast<double>(std::max<int64_t>(node.visits, 1))));
    const double e = options_.e * (tree_range_ ? ValueSpread() : 1.0);
    const double entropy_scale =
        e * (options_.entropy_decay == EntropyDecay::kUcb ? sqrt_log_n : 1.0);
    for (int i = 0; i < tree_.num_actions(); ++i) {
      const ActionNode& a = tree_.action(node.first_action + i);
      if (a.visits < query.min_visits || a.visits == 0) continue;
      TreeNode out;
      out.parent = at;
      out.belief = false;
      out.index = i;
      out.depth = depth;
      out.visits = a.visits;
      out.q = a.q;
      if (entropy_) {
        const ActionEntropy& x = tree_.entropy_of(node.first_action + i);
        out.dh = Reduction(node, a, x, h);
        out.max_dh = x.max_dh;
        out.entropy_term = entropy_scale * selection_.Information(out.dh, out.max_dh, h) *
                           selection_.EntropyDecayAt(a.visits);
      }
      const int32_t action_at = add(out);
      if (action_at < 0) return view;
      // A belief at depth d is shown, with its actions, when d < max_depth.
      if (depth + 1 >= query.max_depth) continue;
      for (int32_t c = a.first_child; c >= 0; c = tree_.belief(c).next_sibling) {
        if (tree_.belief(c).visits < query.min_visits) continue;
        const int32_t child_at = add(belief_record(c, action_at, depth + 1));
        if (child_at < 0) return view;
        queue.emplace_back(c, child_at);
      }
    }
  }
  return view;
}

}  // namespace pomcpe
