// Copyright 2026 The pomcpe Authors.

#include "view/tree_message.h"

namespace pomcpe {

void AppendTreeMessage(const TreeView& view, const Model& model,
                       pomcpe::v1::Tree* out) {
  const int first = out->nodes_size();
  for (size_t i = 0; i < view.nodes.size(); ++i) {
    const TreeNode& n = view.nodes[i];
    pomcpe::v1::TreeNode* node = out->add_nodes();
    node->set_id(first + static_cast<int32_t>(i));
    node->set_parent(n.parent < 0 ? -1 : first + n.parent);
    node->set_kind(n.belief ? pomcpe::v1::TreeNode::BELIEF : pomcpe::v1::TreeNode::ACTION);
    node->set_index(n.index);
    if (n.belief && !n.observation_values.empty()) {
      node->set_name(ObservationText(model, Observation::Values(n.observation_values)));
      for (double v : n.observation_values) node->add_observation_values(v);
    } else if (n.index >= 0) {
      node->set_name(n.belief ? model.ObservationName(n.index) : model.ActionName(n.index));
    }
    node->set_depth(n.depth);
    node->set_visits(n.visits);
    node->set_q(n.q);
    node->set_dh(n.dh);
    node->set_max_dh(n.max_dh);
    node->set_entropy_term(n.entropy_term);
    node->set_particles(n.particles);
    node->set_belief_entropy(n.belief_entropy);
    node->set_widened(n.widened);
    node->set_effective_particles(n.effective_particles);
  }
  out->set_truncated(view.truncated);
  out->set_tree_nodes(view.tree_nodes);
}

}  // namespace pomcpe
