// Copyright 2026 The pomcpe Authors.

#include "domains/tiger.h"

#include <memory>
#include <string>

#include "domains/registry.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

TEST(Tiger, ListeningHearsTheTigerWithEightyFivePercentAccuracyForOne) {
  const Tiger model;
  Rng rng(11);
  int correct = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const StepResult r = model.Step(Tiger::kTigerRight, Tiger::kListen, rng);
    EXPECT_EQ(r.reward, -1);
    EXPECT_EQ(r.next, Tiger::kTigerRight);
    correct += r.observation == Tiger::kTigerRight;
  }
  EXPECT_NEAR(correct / static_cast<double>(n), 0.85, 0.005);
}

TEST(Tiger, OpeningPaysTenForGoldAndCostsHundredForTheTigerThenResets) {
  const Tiger model;
  Rng rng(12);
  int left_after = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const StepResult gold = model.Step(Tiger::kTigerLeft, Tiger::kOpenRight, rng);
    EXPECT_EQ(gold.reward, 10);
    EXPECT_EQ(gold.outcome, Outcome::kSuccess);
    const StepResult tiger = model.Step(Tiger::kTigerLeft, Tiger::kOpenLeft, rng);
    EXPECT_EQ(tiger.reward, -100);
    EXPECT_EQ(tiger.outcome, Outcome::kFailure);
    EXPECT_FALSE(tiger.terminal);
    left_after += gold.next == Tiger::kTigerLeft;
  }
  EXPECT_NEAR(left_after / static_cast<double>(n), 0.5, 0.02);
  EXPECT_FALSE(model.episodic());
}

// The MDP's greedy policy, derived by hand: a known tiger is best left
// alone, so open the other door (+10, then the problem restarts). The
// .pomdp file's model finds the same policy by value iteration.
TEST(Tiger, TheMdpRolloutOpensTheDoorWithoutTheTigerAsTheFilesMdpPolicyDoes) {
  const Tiger mdp(0.85, /*mdp_rollout=*/true);
  Rng rng(1);
  ASSERT_TRUE(mdp.has_rollout_policy());
  EXPECT_EQ(mdp.RolloutAction(Tiger::kTigerLeft, 0, rng), Tiger::kOpenRight);
  EXPECT_EQ(mdp.RolloutAction(Tiger::kTigerRight, 0, rng), Tiger::kOpenLeft);
  EXPECT_FALSE(Tiger().has_rollout_policy());

  absl::StatusOr<std::unique_ptr<Model>> file = MakeModel(
      "pomdp_file", std::string("path=") + POMCPE_MODELS_DIR + "/tiger.95.pomdp");
  ASSERT_TRUE(file.ok()) << file.status();
  ASSERT_TRUE((*file)->has_rollout_policy());
  for (State s : {Tiger::kTigerLeft, Tiger::kTigerRight}) {
    EXPECT_EQ((*file)->RolloutAction(s, 0, rng), mdp.RolloutAction(s, 0, rng)) << s;
  }
}

TEST(Tiger, TheRegistrysTigerRollsOutWithTheMdpPolicyUnlessAskedForRandom) {
  Rng rng(1);
  absl::StatusOr<std::unique_ptr<Model>> tiger = MakeModel("tiger", "");
  ASSERT_TRUE(tiger.ok()) << tiger.status();
  EXPECT_TRUE((*tiger)->has_rollout_policy());
  EXPECT_EQ((*tiger)->RolloutAction(Tiger::kTigerRight, 0, rng), Tiger::kOpenLeft);
  absl::StatusOr<std::unique_ptr<Model>> random = MakeModel("tiger", "rollout=random");
  ASSERT_TRUE(random.ok()) << random.status();
  EXPECT_FALSE((*random)->has_rollout_policy());
  absl::StatusOr<std::unique_ptr<Model>> wrong = MakeModel("tiger", "rollout=greedy");
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.status().message(), "tiger: parameter rollout must be random or mdp, got 'greedy'");
}

}  // namespace
}  // namespace pomcpe
