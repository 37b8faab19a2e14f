// Copyright 2026 The pomcpe Authors.
//
// Holds a model's Step() to its own Transitions(): over many draws from one
// (s, a), every listed outcome's frequency is within 5 standard errors of its
// probability, its reward is the listed one, and nothing unlisted happens.

#ifndef POMCPE_TESTS_TRANSITION_CHECK_H_
#define POMCPE_TESTS_TRANSITION_CHECK_H_

#include <cmath>
#include <map>
#include <utility>

#include "pomcpe/model.h"
#include "gtest/gtest.h"

namespace pomcpe {

inline void ExpectStepFollowsTransitions(const Model& model, State s, int a,
                                         int draws = 200000) {
  std::map<std::pair<State, int>, int> seen;
  std::map<std::pair<State, int>, double> reward;
  Rng rng(123);
  for (int i = 0; i < draws; ++i) {
    const StepResult r = model.Step(s, a, rng);
    ++seen[{r.next, r.observation}];
    reward[{r.next, r.observation}] = r.reward;
  }
  for (const Transition& t : model.Transitions(s, a)) {
    const std::pair<State, int> key{t.next, t.observation};
    const double freq = seen[key] / static_cast<double>(draws);
    const double se = std::sqrt(t.probability * (1 - t.probability) / draws);
    EXPECT_NEAR(freq, t.probability, 5 * se + 1e-12)
        << "s=" << s << " a=" << a << " s'=" << t.next << " o=" << t.observation;
    if (seen[key] > 0) {
      EXPECT_DOUBLE_EQ(reward[key], t.reward);
    }
    seen.erase(key);
  }
  EXPECT_TRUE(seen.empty()) << "Step() produced an outcome Transitions() does not list";
}

}  // namespace pomcpe

#endif  // POMCPE_TESTS_TRANSITION_CHECK_H_
