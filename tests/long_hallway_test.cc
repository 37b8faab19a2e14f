// Copyright 2026 The pomcpe Authors.
//
// Long Hallway checked against facts derived by hand from the layout in domains/long_hallway.h.

#include "domains/long_hallway.h"

#include <vector>

#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using A = LongHallway;

struct Trajectory {
  double discounted = 0, cumulative = 0;
  int steps = 0;
  bool star = false, terminal = false;
};

Trajectory Play(const LongHallway& model, State s, const std::vector<int>& actions) {
  Rng rng(1);
  Trajectory run;
  double discount = 1;
  for (int a : actions) {
    EXPECT_FALSE(run.terminal) << "action after a terminal state";
    const StepResult r = model.Step(s, a, rng);
    run.discounted += discount * r.reward;
    run.cumulative += r.reward;
    discount *= model.discount();
    ++run.steps;
    run.terminal = r.terminal;
    run.star = r.outcome == Outcome::kSuccess;
    s = r.next;
  }
  return run;
}

std::vector<int> Repeat(int action, int times) { return std::vector<int>(times, action); }

std::vector<int> Concat(std::initializer_list<std::vector<int>> parts) {
  std::vector<int> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// From A facing north: up to D, east to F (the information), back to D,
// north to K, then towards the star.
std::vector<int> OptimalFromA(int k1, int k2, bool left_hallway) {
  return Concat({Repeat(A::kForward, k2 + 1), {A::kTurnRight}, Repeat(A::kForward, 2),
                 Repeat(A::kBackward, 2), {A::kTurnLeft}, Repeat(A::kForward, k1 + 1),
                 {left_hallway ? A::kTurnLeft : A::kTurnRight}, Repeat(A::kForward, 2)});
}

TEST(LongHallway, HasTheSpecifiedStateAndObservationCounts) {
  EXPECT_EQ(LongHallway(1, 1, false).num_states(), (18 + 2 + 2) * 4);
  EXPECT_EQ(LongHallway(2, 2, false).num_states(), (18 + 4 + 4) * 4);
  EXPECT_EQ(LongHallway(1, 1, false).num_rooms(), 11);
  EXPECT_EQ(LongHallway(1, 1, false).num_observations(), 48);
  EXPECT_EQ(LongHallway(1, 1, false).num_actions(), 5);
  int terminal = 0;
  const LongHallway model(1, 1, false);
  for (State s = 0; s < static_cast<State>(model.num_states()); ++s) terminal += model.IsTerminal(s);
  EXPECT_EQ(terminal, 16);
}

TEST(LongHallway, OptimalRunFromAEarnsTheThesisValues) {
  struct Case {
    int k;
    double discounted, cumulative;
  };
  for (const Case& c : {Case{1, 44.8432, 88}, Case{2, 38.5210, 86}}) {
    const LongHallway model(c.k, c.k, false);
    for (bool left : {true, false}) {
      const State start = model.MakeState(left ? A::kLeftHallway : A::kRightHallway, 0, 0, A::kNorth);
      const std::vector<int> plan = OptimalFromA(c.k, c.k, left);
      EXPECT_EQ(static_cast<int>(plan.size()), 11 + 2 * c.k);
      const Trajectory run = Play(model, start, plan);
      EXPECT_TRUE(run.star) << "k=" << c.k << " left=" << left;
      EXPECT_NEAR(run.discounted, c.discounted, 1e-4);
      EXPECT_DOUBLE_EQ(run.cumulative, c.cumulative);
    }
  }
}

TEST(LongHallway, OptimalRunFromEEarnsTheThesisValues) {
  const LongHallway model(1, 1, true);
  for (bool left : {true, false}) {
    const State start = model.MakeState(left ? A::kLeftHallway : A::kRightHallway, 1, 2, A::kWest);
    const std::vector<int> plan =
        Concat({{A::kBackward}, Repeat(A::kForward, 2), {A::kTurnRight}, Repeat(A::kForward, 2),
                {left ? A::kTurnLeft : A::kTurnRight}, Repeat(A::kForward, 2)});
    const Trajectory run = Play(model, start, plan);
    EXPECT_TRUE(run.star);
    EXPECT_NEAR(run.discounted, 59.6105, 1e-4);
    EXPECT_DOUBLE_EQ(run.cumulative, 92);
  }
}

TEST(LongHallway, TheWrongTurnAtKEndsInTheTrap) {
  const LongHallway model(1, 1, false);
  const State start = model.MakeState(A::kLeftHallway, 0, 0, A::kNorth);
  const Trajectory run = Play(model, start, OptimalFromA(1, 1, /*left_hallway=*/false));
  EXPECT_TRUE(run.terminal);
  EXPECT_FALSE(run.star);
  EXPECT_DOUBLE_EQ(run.cumulative, -12 - 100);
}

TEST(LongHallway, OnlyRoomFTellsTheHallwaysApart) {
  for (int k : {0, 1, 3}) {
    const LongHallway model(k, k, false);
    const State per_hallway = model.num_rooms() * 4;
    for (State s = 0; s < per_hallway; ++s) {
      const int left = model.ObservationOf(s), right = model.ObservationOf(s + per_hallway);
      const bool in_f = model.StateToString(s).find("/F/") != std::string::npos;
      if (in_f) {
        EXPECT_NE(left, right) << model.StateToString(s);
        EXPECT_EQ(left / 16, 1);
        EXPECT_EQ(right / 16, 2);
      } else {
        EXPECT_EQ(left, right) << model.StateToString(s);
        EXPECT_EQ(left / 16, 0);
      }
    }
  }
}

TEST(LongHallway, MovesIntoWallsStayPutAndCostOne) {
  const LongHallway model(1, 1, false);
  Rng rng(3);
  const State a_north = model.MakeState(A::kLeftHallway, 0, 0, A::kNorth);
  const StepResult back = model.Step(a_north, A::kBackward, rng);
  EXPECT_EQ(back.next, a_north);
  EXPECT_EQ(back.reward, -1);
  // In A facing north only the front is open: back, left and right are walls.
  EXPECT_EQ(model.ObservationOf(a_north), 2 | 4 | 8);
  const StepResult wait = model.Step(a_north, A::kWait, rng);
  EXPECT_EQ(wait.next, a_north);
  EXPECT_EQ(wait.reward, -1);
}

TEST(LongHallway, StartsInAOrEOfEitherHallwayWithEqualProbability) {
  for (bool at_e : {false, true}) {
    const LongHallway model(1, 1, at_e);
    Rng rng(5);
    int left = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const State s = model.SampleInitialState(rng);
      const std::string name = model.StateToString(s);
      EXPECT_EQ(name.substr(2), at_e ? "E/west" : "A/north");
      left += name[0] == 'L';
    }
    EXPECT_NEAR(left / static_cast<double>(n), 0.5, 0.02);
  }
}

}  // namespace
}  // namespace pomcpe
