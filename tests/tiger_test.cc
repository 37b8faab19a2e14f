// Copyright 2026 The pomcpe Authors.

#include "domains/tiger.h"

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

}  // namespace
}  // namespace pomcpe
