// Copyright 2026 The pomcpe Authors.
//
// ValueScale::kTreeRange: c and e are multiples of the spread of Q in the
// tree, so a search with one c is the same search whatever the scale of the
// model's rewards, which a fixed c in units of return is not.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "domains/long_hallway.h"
#include "domains/tiger.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "tests/planner_testing.h"

namespace pomcpe {
namespace {

// `inner` with every reward multiplied by `factor`. A power of two scales
// every sum and mean the search forms exactly, so decisions stay identical.
class ScaledRewards final : public Model {
 public:
  ScaledRewards(std::shared_ptr<const Model> inner, double factor)
      : inner_(std::move(inner)), factor_(factor) {}
  std::string name() const override { return inner_->name(); }
  int num_actions() const override { return inner_->num_actions(); }
  int num_observations() const override { return inner_->num_observations(); }
  int64_t num_states() const override { return inner_->num_states(); }
  std::string ActionName(int a) const override { return inner_->ActionName(a); }
  std::string ObservationName(int o) const override { return inner_->ObservationName(o); }
  std::string StateToString(State s) const override { return inner_->StateToString(s); }
  double discount() const override { return inner_->discount(); }
  double min_reward() const override { return inner_->min_reward() * factor_; }
  double max_reward() const override { return inner_->max_reward() * factor_; }
  bool episodic() const override { return inner_->episodic(); }
  State SampleInitialState(Rng& rng) const override { return inner_->SampleInitialState(rng); }
  StepResult Step(State s, int a, Rng& rng) const override {
    StepResult r = inner_->Step(s, a, rng);
    r.reward *= factor_;
    return r;
  }
  bool IsTerminal(State s) const override { return inner_->IsTerminal(s); }

 private:
  std::shared_ptr<const Model> inner_;
  double factor_;
};

std::vector<int64_t> RootVisits(std::shared_ptr<const Model> model, PlannerOptions o) {
  auto p = MakePlanner(std::move(model), o);
  std::vector<int64_t> visits;
  if (p == nullptr) return visits;
  auto r = p->Plan(Sims(3000));
  EXPECT_TRUE(r.ok()) << r.status();
  if (r.ok()) {
    for (const ActionStats& a : r->actions) visits.push_back(a.visits);
  }
  return visits;
}

TEST(ValueScale, OnTheTreesRangeOneCIsTheSameSearchAtAnyRewardScale) {
  for (Algorithm algorithm : {Algorithm::kPomcp, Algorithm::kPomcpe}) {
    for (std::shared_ptr<const Model> model : std::vector<std::shared_ptr<const Model>>{
             std::make_shared<Tiger>(), std::make_shared<LongHallway>(1, 1, false)}) {
      PlannerOptions o;
      o.algorithm = algorithm;
      o.value_scale = ValueScale::kTreeRange;
      o.c = 1;
      o.e = 0.25;
      // ScaledRewards lists no distributions, so no belief bound: rollouts
      // on both sides.
      o.leaf_value = LeafValue::kRollout;
      const std::vector<int64_t> base = RootVisits(model, o);
      EXPECT_EQ(RootVisits(std::make_shared<ScaledRewards>(model, 1024.0), o), base)
          << model->name();
      EXPECT_EQ(RootVisits(std::make_shared<ScaledRewards>(model, 1.0 / 64), o), base)
          << model->name();
      // The same c in units of return is another search on another scale.
      o.value_scale = ValueScale::kAbsolute;
      o.c = 50;
      o.e = 12.5;
      EXPECT_NE(RootVisits(std::make_shared<ScaledRewards>(model, 1024.0), o), RootVisits(model, o))
          << model->name();
    }
  }
}

// Scores are sums of rewards and bonuses scaled by the reward range, which
// must stay finite: a range past 1e100 (or not a range at all) is refused
// by name; one just inside is searched, with finite Q.
TEST(ValueScale, AModelWhoseRewardRangeIsBeyond1e100IsRefused) {
  const auto tiger = std::make_shared<Tiger>();  // rewards in [-100, 10]
  for (double factor : {1e99, -1e99, std::nan("")}) {
    auto p = Planner::Create(std::make_shared<ScaledRewards>(tiger, factor), PlannerOptions{});
    ASSERT_FALSE(p.ok()) << factor;
    EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(p.status().message(), ::testing::HasSubstr("reward range")) << factor;
  }
  PlannerOptions o;
  o.leaf_value = LeafValue::kRollout;
  auto p = MakePlanner(std::make_shared<ScaledRewards>(tiger, 1e97), o);
  ASSERT_NE(p, nullptr);
  auto r = p->Plan(Sims(200));
  ASSERT_TRUE(r.ok()) << r.status();
  for (const ActionStats& a : r->actions) EXPECT_TRUE(std::isfinite(a.q)) << a.action;
}

// The range is that of the tree being searched: an Advance that keeps a
// subtree keeps it, one that keeps nothing begins a new tree, as Restore
// does, with the reward range.
TEST(ValueScale, OnTheTreesRangeAnAdvanceThatKeepsNothingStartsTheRangeAnew) {
  PlannerOptions o;
  o.value_scale = ValueScale::kTreeRange;
  auto tiger = std::make_shared<Tiger>();  // reward range 110
  for (bool keep : {true, false}) {
    auto p = MakePlanner(tiger, o);
    ASSERT_NE(p, nullptr);
    // Four simulations: every action once, and most (action, observation)
    // pairs still without a child.
    ASSERT_TRUE(p->Plan(Sims(4)).ok());
    const double spread = p->TEST_ValueSpread();
    ASSERT_NE(spread, 110.0);
    int action = -1, observation = -1;
    for (int a = 0; a < tiger->num_actions() && action < 0; ++a) {
      for (int z = 0; z < tiger->num_observations(); ++z) {
        bool seen = false;
        for (const RootChild& c : p->TEST_RootChildren(a)) seen |= c.observation == z;
        if (seen == keep) {
          action = a;
          observation = z;
          break;
        }
      }
    }
    ASSERT_GE(action, 0) << keep;
    ASSERT_TRUE(p->Advance(action, observation).ok()) << keep;
    EXPECT_EQ(p->TEST_ValueSpread(), keep ? spread : 110.0) << keep;
  }
}

TEST(ValueScale, DefaultsAreUnitlessOnTheTreesRangeAndTheRewardRangeOtherwise) {
  Tiger tiger;  // rewards in [-100, 10]
  EXPECT_EQ(DefaultExploration(tiger), 110);
  EXPECT_EQ(DefaultEntropyWeight(tiger), 27.5);
  EXPECT_EQ(DefaultExploration(tiger, ValueScale::kTreeRange), 1);
  EXPECT_EQ(DefaultEntropyWeight(tiger, ValueScale::kTreeRange), 0.25);
  // Under the bound no bonus, on either scale.
  EXPECT_EQ(DefaultEntropyWeight(tiger, ValueScale::kAbsolute, LeafValue::kBeliefBound), 0);
  EXPECT_EQ(DefaultEntropyWeight(tiger, ValueScale::kTreeRange, LeafValue::kBeliefBound), 0);
  PlannerOptions o;
  o.value_scale = ValueScale::kTreeRange;
  o.leaf_value = LeafValue::kRollout;
  auto p = MakePlanner(std::make_shared<Tiger>(), o);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->options().c, 1);
  EXPECT_EQ(p->options().e, 0.25);
  EXPECT_EQ(ValueScaleName(ValueScale::kTreeRange), std::string("tree_range"));
  EXPECT_EQ(*ParseValueScale("absolute"), ValueScale::kAbsolute);
  EXPECT_FALSE(ParseValueScale("relative").ok());
}

}  // namespace
}  // namespace pomcpe
