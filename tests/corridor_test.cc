// Copyright 2026 The pomcpe Authors.
//
// The corridor family (models/corridors/, written by scripts/corridors):
// each file is the corridor its name says, read off the file's model by
// hand-derived facts, and the optimum recorded beside it (computed by the
// script's own dynamic programming) is the exact value of the file as this
// project's parser reads it, computed again here by a separate solver
// (tests/exact_belief_value.h); with a noiseless sensor it is the closed
// form of walking west, sensing once, walking back and opening.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "domains/registry.h"
#include "gtest/gtest.h"
#include "tests/corridor_optima.h"
#include "tests/exact_belief_value.h"

namespace pomcpe {
namespace {

using testing_corridors::Corridor;
using testing_corridors::CorridorPath;
using testing_corridors::ReadOptima;

std::unique_ptr<Model> Load(const Corridor& c) {
  absl::StatusOr<std::unique_ptr<Model>> model =
      MakeModel("pomdp_file", "path=" + CorridorPath(c.file));
  EXPECT_TRUE(model.ok()) << c.file << ": " << model.status();
  return model.ok() ? *std::move(model) : nullptr;
}

// States are listed c0a .. c(L-1)a, c0b .. c(L-1)b, done; actions west,
// east, sense, open_a, open_b; observations none, a, b.
State Cell(const Corridor& c, int cell, bool prize_a) {
  return static_cast<State>((prize_a ? 0 : c.length) + cell);
}

TEST(Corridors, EachFileIsTheCorridorItsNameSays) {
  const std::vector<Corridor> family = ReadOptima();
  ASSERT_EQ(family.size(), 8u);
  for (const Corridor& c : family) {
    SCOPED_TRACE(c.file);
    const std::unique_ptr<Model> model = Load(c);
    ASSERT_NE(model, nullptr);
    const int L = c.length;
    EXPECT_EQ(model->num_states(), 2 * L + 1);
    EXPECT_EQ(model->num_actions(), 5);
    EXPECT_EQ(model->num_observations(), 3);
    EXPECT_DOUBLE_EQ(model->discount(), 0.95);
    // The agent starts in the east cell; the prize is a or b, even odds.
    const auto start = model->InitialDistribution();
    ASSERT_EQ(start.size(), 2u);
    for (const auto& [s, p] : start) {
      EXPECT_TRUE(s == Cell(c, L - 1, true) || s == Cell(c, L - 1, false));
      EXPECT_DOUBLE_EQ(p, 0.5);
    }
    const State done = static_cast<State>(2 * L);
    for (bool a : {true, false}) {
      // Walls: west in cell 0 and east in cell L - 1 stay, at a cost of 1.
      const auto wall = model->Transitions(Cell(c, 0, a), 0);
      ASSERT_EQ(wall.size(), 1u);
      EXPECT_EQ(wall[0].next, Cell(c, 0, a));
      EXPECT_DOUBLE_EQ(wall[0].reward, -1);
      // The right door pays 100, the wrong one -100; both end in `done`.
      const auto right = model->Transitions(Cell(c, L - 1, a), a ? 3 : 4);
      const auto wrong = model->Transitions(Cell(c, L - 1, a), a ? 4 : 3);
      ASSERT_EQ(right.size(), 1u);
      ASSERT_EQ(wrong.size(), 1u);
      EXPECT_EQ(right[0].next, done);
      EXPECT_DOUBLE_EQ(right[0].reward, 100);
      EXPECT_DOUBLE_EQ(wrong[0].reward, -100);
      // A door anywhere else is a wall: -1, nothing happens.
      const auto elsewhere = model->Transitions(Cell(c, 0, a), 3);
      ASSERT_EQ(elsewhere.size(), 1u);
      EXPECT_EQ(elsewhere[0].next, Cell(c, 0, a));
      EXPECT_DOUBLE_EQ(elsewhere[0].reward, -1);
      // Sensing in cell 0 names the prize's door with probability p; in
      // the east cell it says nothing.
      double says_right = 0;
      for (const Transition& t : model->Transitions(Cell(c, 0, a), 2)) {
        if (t.observation == (a ? 1 : 2)) says_right += t.probability;
      }
      EXPECT_NEAR(says_right, c.accuracy, 1e-12);
      for (const Transition& t : model->Transitions(Cell(c, L - 1, a), 2)) {
        EXPECT_EQ(t.observation, 0);
      }
    }
    // `done` absorbs at no cost.
    for (int action = 0; action < 5; ++action) {
      for (const Transition& t : model->Transitions(done, action)) {
        EXPECT_EQ(t.next, done);
        EXPECT_DOUBLE_EQ(t.reward, 0);
      }
    }
  }
}

TEST(Corridors, RecordedOptimaAreTheExactValuesOfTheFiles) {
  for (const Corridor& c : ReadOptima()) {
    SCOPED_TRACE(c.file);
    const std::unique_ptr<Model> model = Load(c);
    ASSERT_NE(model, nullptr);
    testing_support::ExactBeliefValue exact(*model, c.horizon);
    const double value = exact.FromStart();
    EXPECT_NEAR(value, c.optimum, 1e-4);
    if (c.accuracy == 1.0) {
      // West L - 1 steps, sense, east L - 1 steps at -1 each, then the
      // right door at step 2L - 1.
      const double g = std::pow(0.95, 2 * c.length - 1);
      EXPECT_NEAR(value, -(1 - g) / (1 - 0.95) + 100 * g, 1e-9);
    } else {
      // A noisy sensor is worth less than a noiseless one, and more than
      // opening blind (0).
      EXPECT_GT(value, 0);
    }
  }
}

}  // namespace
}  // namespace pomcpe
