// Copyright 2026 The pomcpe Authors.
//
// The entropy term of planner/selection.h on a hand-built belief node, where
// every score can be worked out by hand: c = 0 and no gate, so an action
// scores Q + e (DH + maxDH) / sqrt(log(n + 1)).

#include "planner/selection.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "gtest/gtest.h"

namespace pomcpe {
namespace {

struct Action {
  double q;
  double max_dh;
};

// A root holding `states` equally likely states (H = log states) whose two
// actions have 100 visits each, children as uncertain as the root (DH = 0),
// and the given Q and maxDH.
SearchTree TwoActionRoot(int states, Action a0, Action a1) {
  SearchTree tree(/*num_actions=*/2, /*entropy=*/true);
  SearchTree::BeliefNode& root = tree.belief(tree.root());
  for (int s = 0; s < states; ++s) root.particles.AddMany(static_cast<State>(s), 100);
  root.particles.RecomputeEntropy();
  tree.Expand(tree.root());
  tree.belief(tree.root()).visits = 200;
  const double h = tree.belief(tree.root()).particles.entropy();
  const Action actions[] = {a0, a1};
  for (int i = 0; i < 2; ++i) {
    const int32_t an = tree.belief(tree.root()).first_action + i;
    tree.action(an).q = actions[i].q;
    tree.action(an).visits = 100;
    tree.action(an).explore = 0.1;
    tree.entropy_of(an).sum_nh = 100 * h;
    tree.entropy_of(an).max_dh = actions[i].max_dh;
  }
  return tree;
}

int Selected(const SearchTree& tree, bool cap) {
  PlannerOptions o;
  o.c = 0;
  o.e = 1;
  o.entropy_gate = 0;
  o.entropy_cap = cap;
  Rng rng(1);
  const int32_t root = tree.root();
  return ActionSelection(o).Select(tree, root, tree.belief(root).particles.entropy(), 1.0, rng);
}

// Action 0 finds a reduction of 2 nats below; action 1 has the higher Q and
// 0.5 nats. decay(100) = 1 / sqrt(log 101) = 0.466.
constexpr Action kFarReduction = {0.0, 2.0};
constexpr Action kBetterValue = {0.2, 0.5};

TEST(ActionSelection, WithoutTheCapAReductionBelowOutweighsValue) {
  // 2 * 0.466 = 0.93 against 0.2 + 0.5 * 0.466 = 0.43, certain root or not.
  EXPECT_EQ(Selected(TwoActionRoot(1, kFarReduction, kBetterValue), false), 0);
  EXPECT_EQ(Selected(TwoActionRoot(2, kFarReduction, kBetterValue), false), 0);
}

TEST(ActionSelection, CappedAtACertainBeliefTheEntropyTermIsSilent) {
  // H = 0: both terms are capped to 0 and Q decides, as in POMCP.
  const SearchTree certain = TwoActionRoot(1, kFarReduction, kBetterValue);
  ASSERT_EQ(certain.belief(certain.root()).particles.entropy(), 0.0);
  EXPECT_EQ(Selected(certain, true), 1);
}

TEST(ActionSelection, CappedTheInformationCountsAtMostTheBeliefsEntropy) {
  // H = log 2 = 0.693: action 0 counts 0.693 * 0.466 = 0.323 against
  // 0.43. Over 8 states (H = log 8 = 2.08) all 2 nats count again.
  EXPECT_EQ(Selected(TwoActionRoot(2, kFarReduction, kBetterValue), true), 1);
  EXPECT_EQ(Selected(TwoActionRoot(8, kFarReduction, kBetterValue), true), 0);
}

// The argmax as planner/selection.h defines it, one score per action and a
// draw at every tie with the best so far, for c = 1 and no entropy term:
// untried actions score +infinity, tried ones Q + sqrt(log N) / sqrt(n).
int ArgmaxByDefinition(const SearchTree& tree, int32_t b, Rng& rng) {
  const SearchTree::BeliefNode& node = tree.belief(b);
  const double exploration = SqrtLog(std::max<int64_t>(node.visits, 1));
  double best = -std::numeric_limits<double>::infinity();
  int choice = 0;
  uint32_t ties = 0;
  for (int i = 0; i < tree.num_actions(); ++i) {
    const SearchTree::ActionNode& a = tree.action(node.first_action + i);
    const double score = a.visits == 0 ? std::numeric_limits<double>::infinity()
                                       : a.q + exploration * a.explore;
    if (score > best) {
      best = score;
      choice = i;
      ties = 1;
    } else if (score == best && rng.Uniform(++ties) == 0) {
      choice = i;
    }
  }
  return choice;
}

// Nodes of 16 actions, a quarter with every action tried and the rest with
// some untried, whose tried actions share a few (Q, visits) pairs so that
// ties among them, before and after the first untried action, are common:
// Select must choose the same action and leave the generator where the
// definition leaves it, draw for draw.
TEST(ActionSelection, ChoosesAndDrawsExactlyAsTheDefinition) {
  constexpr int kActions = 16;
  for (bool entropy : {false, true}) {
    PlannerOptions o;
    o.algorithm = entropy ? Algorithm::kPomcpe : Algorithm::kPomcp;
    o.c = 1;
    o.e = 0;  // POMCPe's arrays are read, but its term adds nothing
    o.entropy_gate = 0;
    const ActionSelection selection(o);
    Rng layout(7);
    int untried_phase = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      SearchTree tree(kActions, entropy);
      tree.Expand(tree.root());
      SearchTree::BeliefNode& root = tree.belief(tree.root());
      root.visits = 1 + layout.Uniform(40);
      // An action is untried with odds 0, 1/8, 2/8 or 3/8, by node.
      const uint32_t untried_eighths = layout.Uniform(4);
      bool any_untried = false;
      for (int i = 0; i < kActions; ++i) {
        SearchTree::ActionNode& a = tree.action(root.first_action + i);
        a.visits = layout.Uniform(8) < untried_eighths ? 0 : 1 + layout.Uniform(2);
        a.q = a.visits == 0 ? 0.0 : static_cast<double>(layout.Uniform(2));
        a.explore = InvSqrt(a.visits);
        any_untried |= a.visits == 0;
      }
      untried_phase += any_untried;
      Rng by_select(trial), by_definition(trial);
      const int chosen = selection.Select(tree, tree.root(), 0.0, 1.0, by_select);
      ASSERT_EQ(chosen, ArgmaxByDefinition(tree, tree.root(), by_definition)) << trial;
      ASSERT_TRUE(by_select == by_definition) << "trial " << trial << ": other draws";
      if (any_untried) {
        ASSERT_EQ(tree.action(tree.belief(tree.root()).first_action + chosen).visits, 0);
      }
    }
    // Both phases were exercised.
    EXPECT_GT(untried_phase, 10000);
    EXPECT_LT(untried_phase, 17000);
  }
}

}  // namespace
}  // namespace pomcpe
