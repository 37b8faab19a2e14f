// Copyright 2026 The pomcpe Authors.
//
// The one-tree search recurses once per tree level: a horizon deeper than
// the calling thread's stack must not overflow it (planner/deep_stack.h).

#include <memory>
#include <string>

#include "gtest/gtest.h"
#include "planner/deep_stack.h"
#include "planner/planner.h"
#include "tests/planner_testing.h"

namespace pomcpe {
namespace {

// One state, one action, one observation, no discount: only max_depth ends
// a simulation, and every simulation adds one level to a single chain.
class Chain final : public Model {
 public:
  std::string name() const override { return "chain"; }
  int num_actions() const override { return 1; }
  int num_observations() const override { return 1; }
  std::string ActionName(int) const override { return "go"; }
  std::string ObservationName(int) const override { return "same"; }
  std::string StateToString(State) const override { return "s"; }
  double discount() const override { return 1.0; }
  double min_reward() const override { return 0; }
  double max_reward() const override { return 1; }
  bool episodic() const override { return false; }
  State SampleInitialState(Rng&) const override { return 0; }
  StepResult Step(State, int, Rng&) const override { return {0, 0, 1.0, false, Outcome::kNone}; }
  bool IsTerminal(State) const override { return false; }
};

TEST(DeepSearch, AHorizonDeeperThanTheCallersStackDoesNotOverflowIt) {
  PlannerOptions o;
  o.algorithm = Algorithm::kPomcpe;
  o.max_depth = 6000;
  o.particles = 1;
  auto planner = MakePlanner(std::make_shared<Chain>(), o);
  // 256 KiB of stack for the caller: a tree 5 000 levels deep needs several
  // times that, so a search on this stack would end the process.
  absl::StatusOr<PlanResult> result;
  ASSERT_TRUE(RunOnStack(256 << 10, [&] { result = planner->Plan(Sims(5000)); }));
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_GE(result->max_depth, 4900);
  EXPECT_EQ(result->simulations, 5000);
}

TEST(DeepSearch, RunOnStackRunsTheWorkOnceAndWaitsForIt) {
  int runs = 0;
  EXPECT_TRUE(RunOnStack(1 << 20, [&] { ++runs; }));
  EXPECT_EQ(runs, 1);
}

}  // namespace
}  // namespace pomcpe
