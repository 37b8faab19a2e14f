// Copyright 2026 The pomcpe Authors.
//
// A GetTree answer for people: an indented outline, or a Graphviz graph
// (`pomcpe tree SESSION --format=dot | dot -Tsvg > tree.svg`).

#ifndef POMCPE_VIEW_TREE_FORMAT_H_
#define POMCPE_VIEW_TREE_FORMAT_H_

#include <string>

#include "pomcpe/v1/planner_service.pb.h"

namespace pomcpe {

// One line per node, children indented under their parent: belief nodes
// with visits, particles and entropy; action nodes with visits, Q and,
// when the search is POMCPe's, DH, maxDH and the entropy term.
std::string TreeText(const pomcpe::v1::Tree& tree);

// A `digraph`, drawn left to right: belief nodes as ellipses named by the
// observation that reached them, action nodes as boxes named by the action;
// an action's box is drawn bolder the larger its share of its parent's
// visits, and shaded when its DH is positive.
std::string TreeDot(const pomcpe::v1::Tree& tree);

}  // namespace pomcpe

#endif  // POMCPE_VIEW_TREE_FORMAT_H_
