// Copyright 2026 The pomcpe Authors.

#include "domains/rocksample.h"

#include <cmath>

#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using RS = RockSample;

TEST(RockSample, UsesThePublishedLayoutFor7x8) {
  const RS model = *RS::Create(7, 8);
  ASSERT_EQ(model.rocks().size(), 8u);
  EXPECT_EQ(model.rocks()[0].x, 2);
  EXPECT_EQ(model.rocks()[0].y, 0);
  EXPECT_EQ(model.rocks()[7].x, 1);
  EXPECT_EQ(model.rocks()[7].y, 6);
  EXPECT_EQ(model.start().x, 0);
  EXPECT_EQ(model.start().y, 3);
  EXPECT_EQ(model.num_actions(), 13);
  EXPECT_EQ(model.num_states(), (49 + 7) * 256);  // the exit keeps its row: 7 exit cells
  const RS big = *RS::Create(11, 11);
  EXPECT_EQ(big.start().y, 5);
  EXPECT_EQ(big.rocks()[10].x, 9);
  EXPECT_EQ(big.rocks()[10].y, 9);
}

TEST(RockSample, SensorAccuracyHalvesItsEdgeEveryTwentyCells) {
  const RS model = *RS::Create(7, 8);
  EXPECT_DOUBLE_EQ(model.CheckAccuracy(2, 0, 0), 1.0);  // on the rock
  const double d = std::hypot(0 - 2, 3 - 0);
  EXPECT_NEAR(model.CheckAccuracy(0, 3, 0), (1 + std::pow(2.0, -d / 20)) / 2, 1e-12);
}

TEST(RockSample, SamplingPaysTenForGoodMinusTenForBadAndSpendsTheRock) {
  const RS model = *RS::Create(7, 8);
  Rng rng(1);
  const State on_good = RS::MakeState(2, 0, 0b1);
  const StepResult first = model.Step(on_good, RS::kSample, rng);
  EXPECT_EQ(first.reward, 10);
  EXPECT_EQ(RS::GoodMask(first.next), 0u);
  EXPECT_EQ(model.Step(first.next, RS::kSample, rng).reward, -10);
  EXPECT_EQ(model.Step(RS::MakeState(1, 1, 0xff), RS::kSample, rng).reward, 0);  // no rock
}

TEST(RockSample, MovingEastOffTheGridExitsWithTen) {
  const RS model = *RS::Create(7, 8);
  Rng rng(1);
  const StepResult exit = model.Step(RS::MakeState(6, 2, 0), RS::kEast, rng);
  EXPECT_TRUE(exit.terminal);
  EXPECT_EQ(exit.reward, 10);
  EXPECT_EQ(exit.outcome, Outcome::kSuccess);
  EXPECT_TRUE(model.IsTerminal(exit.next));
  const StepResult wall = model.Step(RS::MakeState(0, 0, 0), RS::kWest, rng);
  EXPECT_EQ(wall.next, RS::MakeState(0, 0, 0));
  EXPECT_EQ(wall.reward, 0);
}

TEST(RockSample, ChecksAtTheRockAreAlwaysRight) {
  const RS model = *RS::Create(7, 8);
  Rng rng(2);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(model.Step(RS::MakeState(2, 0, 0b1), RS::kCheckFirst, rng).observation, RS::kGood);
    EXPECT_EQ(model.Step(RS::MakeState(2, 0, 0b0), RS::kCheckFirst, rng).observation, RS::kBad);
  }
}

TEST(RockSample, PreferredRolloutSamplesGoodReadingsAndLeavesWhenAllAreBad) {
  const RS model = *RS::Create(7, 8);
  Rng rng(3);
  uint64_t memory = model.InitialMemory();
  // Walk to rock 0 at (2, 0) from (0, 3): east twice, south three times.
  for (int a : {RS::kEast, RS::kEast, RS::kSouth, RS::kSouth, RS::kSouth}) {
    memory = model.UpdateMemory(memory, a, RS::kNone);
  }
  memory = model.UpdateMemory(memory, RS::kCheckFirst, RS::kGood);
  EXPECT_EQ(model.RolloutAction(RS::MakeState(2, 0, 0), memory, rng), RS::kSample);
  // After sampling it, rock 0 is no longer a reason to sample here.
  memory = model.UpdateMemory(memory, RS::kSample, RS::kNone);
  for (int i = 0; i < 100; ++i) {
    EXPECT_NE(model.RolloutAction(RS::MakeState(2, 0, 0), memory, rng), RS::kSample);
  }
  // Every rock read bad twice: head for the exit.
  uint64_t all_bad = model.InitialMemory();
  for (int r = 0; r < 8; ++r) {
    all_bad = model.UpdateMemory(all_bad, RS::kCheckFirst + r, RS::kBad);
    all_bad = model.UpdateMemory(all_bad, RS::kCheckFirst + r, RS::kBad);
  }
  EXPECT_EQ(model.RolloutAction(RS::MakeState(0, 3, 0), all_bad, rng), RS::kEast);
}

TEST(RockSample, RejectsSizesItCannotEncode) {
  EXPECT_FALSE(RS::Create(16, 4).ok());
  EXPECT_FALSE(RS::Create(7, 15).ok());
  EXPECT_FALSE(RS::Create(2, 5).ok());
  EXPECT_TRUE(RS::Create(5, 5).ok());
}

}  // namespace
}  // namespace pomcpe
