// Copyright 2026 The pomcpe Authors.
//
// Contracts of search_threads > 1 (planner/root_parallel.cc): valid actions,
// budgets kept, reproducible with a simulation budget, the node limit shared,
// and every tree following the real steps.

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "domains/long_hallway.h"
#include "domains/rocksample.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "tests/planner_testing.h"

namespace pomcpe {
namespace {

// Two states, one action, the state is observed and never changes; state 1
// pays 1 per step, state 0 nothing. With one particle per tree, the trees
// start in different states about half the time.
class ObservedCoin final : public Model {
 public:
  std::string name() const override { return "observed_coin"; }
  int num_actions() const override { return 1; }
  int num_observations() const override { return 2; }
  std::string ActionName(int) const override { return "wait"; }
  std::string ObservationName(int o) const override { return o ? "one" : "zero"; }
  std::string StateToString(State s) const override { return s ? "1" : "0"; }
  double discount() const override { return 0.9; }
  double min_reward() const override { return 0; }
  double max_reward() const override { return 1; }
  bool episodic() const override { return false; }
  State SampleInitialState(Rng& rng) const override { return rng.Uniform(2); }
  StepResult Step(State s, int, Rng&) const override {
    return {s, static_cast<int>(s), static_cast<double>(s), false, Outcome::kNone};
  }
  bool IsTerminal(State) const override { return false; }
};

TEST(RootParallel, SplitsASimulationBudgetAndMergesTheRootStatistics) {
  PlannerOptions o;
  o.search_threads = 2;
  auto p = MakePlanner(std::make_shared<LongHallway>(1, 1, false), o);
  auto r = p->Plan(Sims(10000));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->simulations, 10000);
  int64_t visits = 0;
  for (const ActionStats& a : r->actions) visits += a.visits;
  // Every simulation of both trees, merged, and under the belief bound (the
  // default here) each tree's prior visit of each root action.
  ASSERT_EQ(p->options().leaf_value, LeafValue::kBeliefBound);
  EXPECT_EQ(visits, 10000 + 2 * p->model().num_actions());
  ASSERT_TRUE(RecommendsATriedAction(*r));
  EXPECT_EQ(r->nodes, p->node_count());
  EXPECT_EQ(p->Statistics().actions[r->best_action].visits, r->actions[r->best_action].visits);
}

TEST(RootParallel, IsReproducibleWithASimulationBudget) {
  PlannerOptions o;
  o.search_threads = 3;
  o.seed = 11;
  auto model = std::make_shared<LongHallway>(1, 1, false);
  auto a = MakePlanner(model, o), b = MakePlanner(model, o);
  for (int step = 0; step < 2; ++step) {
    auto ra = a->Plan(Sims(3000)), rb = b->Plan(Sims(3000));
    ASSERT_TRUE(ra.ok() && rb.ok());
    EXPECT_EQ(ra->best_action, rb->best_action);
    EXPECT_EQ(ra->model_steps, rb->model_steps);
    for (size_t i = 0; i < ra->actions.size(); ++i) {
      EXPECT_EQ(ra->actions[i].visits, rb->actions[i].visits);
      EXPECT_EQ(ra->actions[i].q, rb->actions[i].q);
    }
    const int obs = model->ObservationOf(model->MakeState(LongHallway::kLeftHallway, 0, 1, LongHallway::kNorth));
    if (!a->Advance(ra->best_action, obs).ok()) break;
    ASSERT_TRUE(b->Advance(rb->best_action, obs).ok());
  }
}

TEST(ParallelSearch, EitherKindKeepsATimeBudgetAndStopsEveryThread) {
  for (ParallelSearch parallel : {ParallelSearch::kRootTrees, ParallelSearch::kSharedTree}) {
    PlannerOptions o;
    o.search_threads = 2;
    o.parallel_search = parallel;
    auto p = MakePlanner(std::make_shared<LongHallway>(2, 2, false), o);
    Budget b;
    b.time = absl::Milliseconds(100);
    const auto start = std::chrono::steady_clock::now();
    auto r = p->Plan(b);
    const auto wall = std::chrono::steady_clock::now() - start;
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_FALSE(r->stopped_early);
    EXPECT_GT(r->simulations, 2);
    // Generous: sanitizer builds on a loaded machine. A thread that ignored
    // the stop would run until a 10 s test timeout.
    EXPECT_LT(wall, std::chrono::milliseconds(1000)) << ParallelSearchName(parallel);
  }
}

TEST(RootParallel, SharesTheNodeLimitAndFreesEveryTreeWithThePlanner) {
  PlannerOptions o;
  o.search_threads = 2;
  o.max_nodes = 400;
  auto p = MakePlanner(std::make_shared<LongHallway>(2, 2, false), o);
  auto r = p->Plan(Sims(20000));
  ASSERT_TRUE(r.ok());
  EXPECT_LE(r->nodes, 400);
  EXPECT_TRUE(r->tree_full);
  EXPECT_EQ(p->Memory().belief_nodes, r->nodes);
}

TEST(RootParallel, ATreeThatCannotExplainTheObservationRestartsFromTheFirstTreesBelief) {
  auto model = std::make_shared<ObservedCoin>();
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    PlannerOptions o;
    o.algorithm = Algorithm::kPomcp;
    o.particles = 1;
    o.search_threads = 8;
    o.seed = seed;
    auto p = MakePlanner(model, o);
    // The first tree's one particle decides which observation is possible.
    const int seen = static_cast<int>(p->TEST_root_particles().entries()[0].state);
    ASSERT_TRUE(p->Advance(0, seen).ok());
    auto r = p->Plan(Sims(800));
    ASSERT_TRUE(r.ok());
    // Every tree now holds the observed state: Q is that state's value
    // exactly, where a tree left with the other state would pull it off.
    const double value = seen == 1 ? 1.0 : 0.0;
    EXPECT_NEAR(r->actions[0].q * (1 - 0.9), value * (1 - std::pow(0.9, 44)), 0.02)
        << "seed " << seed;
    if (seen == 0) {
      EXPECT_EQ(r->actions[0].q, 0.0) << "seed " << seed;
    }
  }
}

TEST(RootParallel, ThreadCountIsValidated) {
  PlannerOptions o;
  o.search_threads = 0;
  auto bad = Planner::Create(std::make_shared<ObservedCoin>(), o);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("search_threads"), std::string::npos);
  o.search_threads = kMaxSearchThreads + 1;
  EXPECT_FALSE(Planner::Create(std::make_shared<ObservedCoin>(), o).ok());
}

}  // namespace
}  // namespace pomcpe
