// Copyright 2026 The pomcpe Authors.
//
// A GetTree answer for people: an indented outline, or a Graphviz graph
// (`pomcpe tree SESSION --format=dot | dot -Tsvg > tree.svg`).

#ifndef POMCPE_CLIENT_TREE_FORMAT_H_
#define POMCPE_CLIENT_TREE_FORMAT_H_

#include <string>

#include "pomcpe/v1/planner_service.pb.h"

namespace pomcpe {

// One line per node, children indented under their parent: belief nodes
// with visits, particles and entropy; action nodes with visits, Q and,
// when the search is POMCPe's, DH, maxDH and the entropy term.
std::string TreeText(const pomcpe::v1::Tree& tree);

// A `digraph`: belief nodes as ellipses, action nodes as boxes, each edge
// labelled by the observation or action it stands for; an action's box is
// drawn bolder the larger its share of its parent's visits.
std::string TreeDot(const pomcpe::v1::Tree& tree);

}  // namespace pomcpe

#endif  // POMCPE_CLIENT_TREE_FORMAT_H_
