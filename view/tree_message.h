// Copyright 2026 The pomcpe Authors.
//
// TreeView -> pomcpe.v1.Tree: the GetTree answer, and what
// `pomcpe-experiment --tree_dot` draws, so the two show the same fields.

#ifndef POMCPE_VIEW_TREE_MESSAGE_H_
#define POMCPE_VIEW_TREE_MESSAGE_H_

#include "pomcpe/model.h"
#include "planner/planner.h"
#include "pomcpe/v1/planner_service.pb.h"

namespace pomcpe {

// Appends view's nodes to *out in view's order (node i gets id i), actions
// and observations named by `model`, and sets truncated and tree_nodes.
void AppendTreeMessage(const TreeView& view, const Model& model,
                       pomcpe::v1::Tree* out);

}  // namespace pomcpe

#endif  // POMCPE_VIEW_TREE_MESSAGE_H_
