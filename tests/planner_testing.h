// Copyright 2026 The pomcpe Authors.
//
// What the planner's tests share: a planner from options (a test failure,
// not a crash, when they are refused) and a simulation-count budget.

#ifndef POMCPE_TESTS_PLANNER_TESTING_H_
#define POMCPE_TESTS_PLANNER_TESTING_H_

#include <cstdint>
#include <memory>
#include <utility>

#include "gtest/gtest.h"
#include "planner/planner.h"

namespace pomcpe {

inline std::unique_ptr<Planner> MakePlanner(std::shared_ptr<const Model> model,
                                            PlannerOptions o) {
  auto planner = Planner::Create(std::move(model), o);
  EXPECT_TRUE(planner.ok()) << planner.status();
  return planner.ok() ? *std::move(planner) : nullptr;
}

inline Budget Sims(int64_t n) {
  Budget b;
  b.simulations = n;
  return b;
}

// The contract of a successful Plan (planner/planner.h): best_action names
// one of the result's actions, and one that the search tried.
inline ::testing::AssertionResult RecommendsATriedAction(const PlanResult& r) {
  if (r.best_action < 0 || r.best_action >= static_cast<int>(r.actions.size())) {
    return ::testing::AssertionFailure()
           << "best_action " << r.best_action << " is outside [0, " << r.actions.size() << ")";
  }
  if (r.actions[r.best_action].visits <= 0) {
    return ::testing::AssertionFailure() << "best_action " << r.best_action << " was never tried";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace pomcpe

#endif  // POMCPE_TESTS_PLANNER_TESTING_H_
