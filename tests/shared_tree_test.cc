// Copyright 2026 The pomcpe Authors.
//
// Contracts of parallel_search = shared_tree (planner/shared_tree.cc): the
// threads grow one tree, a simulation budget is run exactly, virtual loss
// leaves no trace in Q, the whole node limit applies, and steps work as with
// one thread (time budgets: root_parallel_test.cc, for both kinds). Run under
// TSan by scripts/test.

#include <cmath>
#include <memory>
#include <string>

#include "domains/long_hallway.h"
#include "domains/tiger.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "tests/planner_testing.h"

namespace pomcpe {
namespace {

PlannerOptions Shared(int threads) {
  PlannerOptions o;
  o.search_threads = threads;
  o.parallel_search = ParallelSearch::kSharedTree;
  return o;
}

// One state that pays 1 per step forever, two actions, one observation: every
// simulation returns exactly sum_{d < D} 0.9^d, D the horizon depth.
class Annuity final : public Model {
 public:
  std::string name() const override { return "annuity"; }
  int num_actions() const override { return 2; }
  int num_observations() const override { return 1; }
  std::string ActionName(int a) const override { return a ? "b" : "a"; }
  std::string ObservationName(int) const override { return "o"; }
  std::string StateToString(State) const override { return "s"; }
  double discount() const override { return 0.9; }
  double min_reward() const override { return 0; }
  double max_reward() const override { return 1; }
  bool episodic() const override { return false; }
  State SampleInitialState(Rng&) const override { return 0; }
  StepResult Step(State s, int, Rng&) const override {
    return {s, 0, 1.0, false, Outcome::kNone};
  }
  bool IsTerminal(State) const override { return false; }
};

TEST(SharedTree, RunsASimulationBudgetExactlyOnOneTree) {
  auto p = MakePlanner(std::make_shared<LongHallway>(1, 1, false), Shared(2));
  auto r = p->Plan(Sims(10000));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->simulations, 10000);
  EXPECT_EQ(p->root_visits(), 10000);
  int64_t visits = 0;
  for (const ActionStats& a : r->actions) visits += a.visits;
  // No virtual visit left behind; under the belief bound (the default here)
  // each root action holds one prior visit.
  ASSERT_EQ(p->options().leaf_value, LeafValue::kBeliefBound);
  EXPECT_EQ(visits, 10000 + p->model().num_actions());
  ASSERT_TRUE(RecommendsATriedAction(*r));
  EXPECT_EQ(r->nodes, p->Memory().belief_nodes);  // one tree holds them all
  EXPECT_GT(r->model_steps, r->simulations);
}

TEST(SharedTree, VirtualLossLeavesQTheMeanOfTheRealReturns) {
  // Every return is the same number, so any residue of a virtual loss (which
  // counts 100 c below Q while a simulation is in flight) would show.
  PlannerOptions o = Shared(4);
  o.algorithm = Algorithm::kPomcp;
  o.virtual_loss = 100;
  auto p = MakePlanner(std::make_shared<Annuity>(), o);
  auto r = p->Plan(Sims(20000));
  ASSERT_TRUE(r.ok()) << r.status();
  // The horizon: gamma^d >= epsilon = 0.01 for d < 44.
  const double value = (1 - std::pow(0.9, 44)) / (1 - 0.9);
  for (const ActionStats& a : r->actions) {
    ASSERT_GT(a.visits, 0);
    EXPECT_NEAR(a.q, value, 1e-9 * value) << "action " << a.action;
  }
  // One level down, after a step, the same holds for a return one step shorter.
  int64_t kept = 0;  // the visits of action 0, all through its one child
  for (const ActionStats& a : r->actions) kept += a.action == 0 ? a.visits : 0;
  ASSERT_TRUE(p->Advance(0, 0).ok());
  auto below = p->Statistics();
  const double next = (1 - std::pow(0.9, 43)) / (1 - 0.9);
  int64_t visited = 0;
  for (const ActionStats& a : below.actions) {
    if (a.visits > 0) {
      EXPECT_NEAR(a.q, next, 1e-9 * next) << "action " << a.action;
    }
    visited += a.visits;
  }
  // The child's first visit expanded it; each later one visited an action.
  EXPECT_EQ(visited, kept - 1);
  EXPECT_GT(visited, 0);
}

TEST(SharedTree, HonoursTheWholeNodeLimit) {
  PlannerOptions o = Shared(2);
  o.max_nodes = 400;
  auto p = MakePlanner(std::make_shared<LongHallway>(2, 2, false), o);
  auto r = p->Plan(Sims(20000));
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->tree_full);
  EXPECT_LE(r->nodes, 400);
  EXPECT_GT(r->nodes, 200);  // not split between the threads as trees are
}

TEST(SharedTree, FollowsRealStepsAndKeepsPlanning) {
  auto model = std::make_shared<Tiger>();
  PlannerOptions o = Shared(2);
  auto p = MakePlanner(model, o);
  for (int step = 0; step < 4; ++step) {
    auto r = p->Plan(Sims(4000));
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->simulations, 4000);
    for (const ActionStats& a : r->actions) {
      EXPECT_TRUE(std::isfinite(a.q) && std::isfinite(a.dh) && std::isfinite(a.max_dh));
    }
    // Listen and hear the tiger on the left.
    ASSERT_TRUE(p->Advance(Tiger::kListen, Tiger::kTigerLeft).ok());
  }
  // Four times "left": the root's particles (the old root's subtree, topped
  // up) say so. (Which action the search then picks is not asserted: with
  // random rollouts over a 90-step horizon Tiger's Q values differ by less
  // than their noise, for one thread as for two.)
  BeliefSummary belief = p->Belief(1);
  ASSERT_EQ(belief.top.size(), 1u);
  EXPECT_EQ(belief.top[0].state, static_cast<uint64_t>(Tiger::kTigerLeft));
  EXPECT_GT(belief.top[0].probability, 0.95);
  EXPECT_TRUE(p->Plan(Sims(4000)).ok());
}

TEST(SharedTree, VirtualLossIsValidated) {
  PlannerOptions o = Shared(2);
  o.virtual_loss = -1;
  auto bad = Planner::Create(std::make_shared<Tiger>(), o);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("virtual_loss"), std::string::npos);
  EXPECT_EQ(ParseParallelSearch("shared_tree").value(), ParallelSearch::kSharedTree);
  EXPECT_FALSE(ParseParallelSearch("lock_free").ok());
}

}  // namespace
}  // namespace pomcpe
