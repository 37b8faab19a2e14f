// Copyright 2026 The pomcpe Authors.
//
// The tree a person reads (`pomcpe tree`, `pomcpe-experiment --tree_dot`):
// every node drawn once under its own parent, names escaped, and the tree
// drawn at a traced step is the one that chose that step's action.

#include "view/tree_format.h"

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_split.h"
#include "experiment/runner.h"
#include "view/tree_message.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

v1::TreeNode* Add(v1::Tree* tree, int parent, v1::TreeNode::Kind kind, const std::string& name,
                  int64_t visits) {
  v1::TreeNode* n = tree->add_nodes();
  n->set_id(tree->nodes_size() - 1);
  n->set_parent(parent);
  n->set_kind(kind);
  n->set_name(name);
  n->set_visits(visits);
  return n;
}

// root -> listen (DH > 0) -> "hear \"left\"" ; root -> open\left
v1::Tree SmallTree() {
  v1::Tree tree;
  Add(&tree, -1, v1::TreeNode::BELIEF, "", 10)->set_belief_entropy(0.693);
  v1::TreeNode* listen = Add(&tree, 0, v1::TreeNode::ACTION, "listen", 8);
  listen->set_q(-1.5);
  listen->set_dh(0.25);
  listen->set_entropy_term(3.0);
  Add(&tree, 1, v1::TreeNode::BELIEF, "hear \"left\"", 8)->set_particles(40);
  Add(&tree, 0, v1::TreeNode::ACTION, "open\\left", 2)->set_q(-40);
  tree.set_tree_nodes(2);
  return tree;
}

TEST(TreeFormat, DotDrawsEveryNodeOnceWithOneEdgeFromItsParentAndEscapesNames) {
  const std::string dot = TreeDot(SmallTree());
  EXPECT_THAT(dot, HasSubstr("digraph pomcpe_tree {"));
  for (const char* edge : {"n0 -> n1;", "n1 -> n2;", "n0 -> n3;"}) {
    EXPECT_THAT(dot, HasSubstr(edge));
  }
  const std::vector<std::string> lines = absl::StrSplit(dot, '\n');
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) { return l.find("->") != std::string::npos; }),
            3);
  EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                          [](const std::string& l) { return l.find("[shape=") != std::string::npos; }),
            4);
  EXPECT_THAT(dot, HasSubstr("hear \\\"left\\\""));
  EXPECT_THAT(dot, HasSubstr("open\\\\left"));
  // Only the action expected to reduce entropy is shaded.
  for (const std::string& l : lines) {
    if (l.rfind("  n1 [", 0) == 0) {
      EXPECT_THAT(l, HasSubstr("fillcolor"));
    }
    if (l.rfind("  n3 [", 0) == 0) {
      EXPECT_THAT(l, Not(HasSubstr("fillcolor")));
    }
  }
  // The busier action is drawn bolder: 8 of 10 visits against 2 of 10.
  EXPECT_THAT(dot, HasSubstr("n1 [shape=box, penwidth=4.2"));
  EXPECT_THAT(dot, HasSubstr("n3 [shape=box, penwidth=1.8"));
}

TEST(TreeFormat, TextIndentsEachNodeUnderItsParentAndCountsBeliefNodes) {
  EXPECT_EQ(TreeText(SmallTree()),
            "b root  n=10  particles=0  H=0.693\n"
            "  a listen  n=8  Q=-1.500  DH=0.250  maxDH=0.000  entropy term=3.000\n"
            "    b o=hear \"left\"  n=8  particles=40  H=0.000\n"
            "  a open\\left  n=2  Q=-40.000\n"
            "2 of 2 belief nodes shown\n");
}

TEST(TreeFormat, TraceShowsTheTreeThatChoseEachStepsAction) {
  ExperimentConfig c;
  c.domain = "tiger";
  c.sims_per_step = 500;
  c.max_steps = 6;
  int calls = 0;
  std::ostringstream trace;
  auto traced = TraceEpisode(c, 0, trace, [&](int step, const Model& model,
                                              const Planner& planner) -> absl::Status {
    EXPECT_EQ(step, ++calls);
    v1::Tree tree;
    AppendTreeMessage(planner.Tree({}), model, &tree);
    EXPECT_GE(tree.nodes(0).visits(), c.sims_per_step);
    int actions = 0;
    for (const v1::TreeNode& n : tree.nodes()) {
      if (n.parent() == 0) {
        ++actions;
        EXPECT_EQ(n.name(), model.ActionName(n.index()));
      }
    }
    EXPECT_EQ(actions, model.num_actions());
    return absl::OkStatus();
  });
  ASSERT_TRUE(traced.ok()) << traced.status();
  EXPECT_EQ(calls, traced->steps);

  auto failed = TraceEpisode(c, 0, trace, [](int, const Model&, const Planner&) {
    return absl::PermissionDeniedError("cannot write step-001.dot");
  });
  EXPECT_EQ(failed.status().code(), absl::StatusCode::kPermissionDenied);
}

}  // namespace
}  // namespace pomcpe
