// Copyright 2026 The pomcpe Authors.
//
// The example Light Dark plugin (examples/plugins/light_dark), loaded as a
// server loads it, held to facts derived by hand from its definition
// (Sunberg & Kochenderfer's SimpleLightDark): moves, the stop and its
// rewards, the observation's density at chosen points and its spread, and
// the fully observed rollout's return. Then the planner with observation
// widening against it: episodes at small budgets that a planner which
// ignores what it observes loses.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "domains/registry.h"
#include "experiment/runner.h"
#include "planner/planner.h"
#include "tests/plugin_domain.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

enum { kLeft10 = 0, kLeft1, kStop, kRight1, kRight10 };
// State = position + 30; 61 after the stop.
State At(int position) { return static_cast<State>(position + 30); }
constexpr State kStopped = 61;

std::shared_ptr<const Model> LoadLightDark(const std::string& params = "") {
  return LoadPluginDomain(LIGHT_DARK_PLUGIN, "light_dark", params);
}

TEST(LightDarkPlugin, ItsSpacesRewardsAndStartAreTheSources) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->num_actions(), 5);
  EXPECT_EQ(m->num_observations(), 0);
  EXPECT_EQ(m->observation_dimensions(), 1);
  EXPECT_TRUE(m->has_observation_probability());
  EXPECT_EQ(m->num_states(), 62);
  EXPECT_EQ(m->discount(), 0.95);
  EXPECT_EQ(m->min_reward(), -100);
  EXPECT_EQ(m->max_reward(), 100);
  EXPECT_TRUE(m->episodic());
  EXPECT_EQ(m->ActionName(kLeft10), "move-10");
  EXPECT_EQ(m->ActionName(kStop), "stop");
  EXPECT_EQ(m->ActionName(kRight1), "move+1");
  // Uniform over the 61 positions: each seen about 1/61 of 61 000 draws.
  Rng rng(7);
  std::vector<int> seen(62, 0);
  for (int i = 0; i < 61'000; ++i) ++seen[m->SampleInitialState(rng)];
  EXPECT_EQ(seen[kStopped], 0);
  for (int p = -30; p <= 30; ++p) EXPECT_NEAR(seen[At(p)], 1000, 130) << "position " << p;
}

TEST(LightDarkPlugin, MovesAreClampedAndCostOne) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  Rng rng(1);
  struct Case {
    int from, action, to;
  } cases[] = {{0, kRight10, 10}, {25, kRight10, 30}, {30, kRight1, 30}, {-30, kLeft1, -30},
               {-25, kLeft10, -30}, {3, kLeft1, 2}, {-7, kRight1, -6}, {12, kLeft10, 2}};
  for (const Case& c : cases) {
    const StepResult r = m->Step(At(c.from), c.action, rng);
    EXPECT_EQ(r.next, At(c.to)) << c.from << " " << m->ActionName(c.action);
    EXPECT_EQ(r.reward, -1);
    EXPECT_FALSE(r.terminal);
    EXPECT_EQ(r.outcome, Outcome::kNone);
  }
}

TEST(LightDarkPlugin, StoppingEndsTheEpisodeWithPlusOrMinusAHundred) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  Rng rng(1);
  const StepResult home = m->Step(At(0), kStop, rng);
  EXPECT_EQ(home.next, kStopped);
  EXPECT_EQ(home.reward, 100);
  EXPECT_TRUE(home.terminal);
  EXPECT_EQ(home.outcome, Outcome::kSuccess);
  for (int p : {1, -1, 10, -30, 30}) {
    const StepResult away = m->Step(At(p), kStop, rng);
    EXPECT_EQ(away.reward, -100) << p;
    EXPECT_TRUE(away.terminal);
    EXPECT_EQ(away.outcome, Outcome::kFailure);
  }
  EXPECT_TRUE(m->IsTerminal(kStopped));
  EXPECT_FALSE(m->IsTerminal(At(0)));
}

TEST(LightDarkPlugin, TheObservationDensityIsNormalWithDeviationTheDistanceFromTheLight) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  // In the light (10) the deviation is 0.0001: the density at the mean is
  // 1 / (0.0001 sqrt(2 pi)) = 3989.42...
  double o = 10;
  EXPECT_NEAR(m->ObservationDensity(At(10), kRight1, &o), 3989.4228, 1e-3);
  o = 10.0001;  // one deviation off: times exp(-1/2)
  EXPECT_NEAR(m->ObservationDensity(At(10), kRight1, &o), 3989.4228 * std::exp(-0.5), 1e-3);
  // At 0 the deviation is 10.0001.
  o = 0;
  EXPECT_NEAR(m->ObservationDensity(At(0), kLeft1, &o), GaussianDensity(0, 0, 10.0001), 1e-12);
  EXPECT_NEAR(m->ObservationDensity(At(0), kLeft1, &o), 0.0398938, 1e-6);
  o = -20.0002;
  EXPECT_NEAR(m->ObservationDensity(At(0), kLeft1, &o), 0.0398938 * std::exp(-2.0), 1e-7);
  // At -30: deviation 40.0001.
  o = 5;
  EXPECT_NEAR(m->ObservationDensity(At(-30), kLeft1, &o), GaussianDensity(5, -30, 40.0001), 1e-12);
}

TEST(LightDarkPlugin, ObservationsAreDrawnFromThatDensity) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  Rng rng(3);
  // From -1, move+1 reaches 0: observations N(0, 10.0001^2).
  constexpr int kDraws = 20'000;
  double sum = 0, squares = 0;
  int within_one_sigma = 0;
  for (int i = 0; i < kDraws; ++i) {
    double o = 0;
    const StepResult r = m->StepObserving(At(-1), kRight1, rng, &o);
    ASSERT_EQ(r.next, At(0));
    ASSERT_EQ(r.observation, -1);
    sum += o;
    squares += o * o;
    if (std::abs(o) <= 10.0001) ++within_one_sigma;
  }
  const double mean = sum / kDraws;
  const double sd = std::sqrt(squares / kDraws - mean * mean);
  EXPECT_NEAR(mean, 0, 0.3);  // 4 standard errors (10 / sqrt(20 000) = 0.07)
  EXPECT_NEAR(sd, 10.0001, 0.25);
  EXPECT_NEAR(within_one_sigma / double{kDraws}, 0.6827, 0.015);
  // In the light the observation is the position to 1e-4 or so.
  for (int i = 0; i < 100; ++i) {
    double o = 0;
    m->StepObserving(At(9), kRight1, rng, &o);
    EXPECT_NEAR(o, 10, 0.0006);
  }
}

TEST(LightDarkPlugin, TheFullyObservedRolloutWalksHomeTheShortestWay) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  ASSERT_TRUE(m->has_rollout_policy());
  Rng rng(5);
  // sum_{t<k} -0.95^t + 0.95^k * 100 for a walk of k moves, then the stop.
  auto walk = [](int k) { return -(1 - std::pow(0.95, k)) / 0.05 + std::pow(0.95, k) * 100; };
  struct Case {
    int from, moves;
  } cases[] = {{0, 0}, {10, 1}, {-10, 1}, {1, 1}, {30, 3}, {5, 5},
               {6, 5},  // -10 to -4, then four +1
               // The clamp at the ends is a shortcut: -26, -30, -20, -10, 0;
               // 15, 25, 30, 20, 10, 0 (five moves, where 15, 5, 4, ... is six).
               {-26, 4}, {25, 4}, {15, 5}, {-15, 5}};
  for (const Case& c : cases) {
    const Model::RolloutReturn r = m->Rollout(At(c.from), 0, 100, 0.95, rng);
    EXPECT_NEAR(r.value, walk(c.moves), 1e-9) << "from " << c.from;
    EXPECT_EQ(r.steps, c.moves + 1) << "from " << c.from;
  }
  std::shared_ptr<const Model> random = LoadLightDark("rollout=random");
  ASSERT_NE(random, nullptr);
  EXPECT_FALSE(random->has_rollout_policy());
  EXPECT_FALSE(MakeModel("light_dark", "rollout=psychic").ok());
}

// The planner: a search whose tree widens observations, and an Advance
// that weighs the root's particles by the real observation.
TEST(LightDarkPlanner, AdvanceWeighsTheBeliefByTheObservation) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  PlannerOptions options;
  options.seed = 11;
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(m, options);
  ASSERT_TRUE(planner.ok()) << planner.status();
  EXPECT_EQ((*planner)->options().k_observation, kDefaultObservationWidening);
  EXPECT_EQ((*planner)->options().e, 0);  // not yet on weighted beliefs
  // Observing 10 exactly after move+1: only the particles now in the light
  // (at 10, from 9) explain it; the rest are 3989 / 0.04 times less likely.
  ASSERT_TRUE((*planner)->Advance(kRight1, Observation::Values({10.0})).ok());
  const BeliefSummary b = (*planner)->Belief(3);
  ASSERT_FALSE(b.top.empty());
  EXPECT_EQ(b.top[0].name, "at 10");
  EXPECT_GT(b.top[0].probability, 0.99);
  // Wrong shapes are refused, the planner unchanged.
  EXPECT_EQ((*planner)->Advance(kRight1, Observation::Values({})).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ((*planner)->Advance(kRight1, Observation::Values({1, 2})).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ((*planner)->Advance(kRight1, Observation::Values({NAN})).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ((*planner)->Advance(kRight1, 0).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ((*planner)->Belief(1).top[0].name, "at 10");
}

TEST(LightDarkPlanner, OptionsThatCannotWidenAreRefused) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  PlannerOptions off;
  off.k_observation = 0;
  EXPECT_THAT(Planner::Create(m, off).status().message(),
              testing::HasSubstr("k_observation must be > 0"));
  PlannerOptions shared;
  shared.search_threads = 2;
  shared.parallel_search = ParallelSearch::kSharedTree;
  EXPECT_THAT(Planner::Create(m, shared).status().message(), testing::HasSubstr("root_trees"));
  PlannerOptions bonus;
  bonus.e = 10;
  EXPECT_THAT(Planner::Create(m, bonus).status().message(),
              testing::HasSubstr("not yet defined on a belief of weighted particles"));
  PlannerOptions alpha;
  alpha.alpha_observation = 2;
  EXPECT_FALSE(Planner::Create(m, alpha).ok());
}

// Where the agent ends: the share of episodes that stop at the origin.
double HomeShare(const std::shared_ptr<const Model>& m, const PlannerOptions& base, int episodes,
                 int64_t sims, double* mean_return) {
  int home = 0;
  double total = 0;
  for (int i = 0; i < episodes; ++i) {
    PlannerOptions o = base;
    o.seed = PlannerSeed(2027, i);
    absl::StatusOr<EpisodeResult> r =
        RunEpisode(m, o, sims, absl::ZeroDuration(), 100, WorldSeed(2027, i));
    EXPECT_TRUE(r.ok()) << r.status();
    if (!r.ok()) return 0;
    home += r->successes;
    total += r->discounted;
  }
  *mean_return = total / episodes;
  return static_cast<double>(home) / episodes;
}

// The statistical test the issue asks for: at 2 000 simulations a step, the
// widened search finds its way to the light and then home in most
// episodes. A search that cannot tell observations apart below the root
// (one child per action: k_observation with alpha 0 lets no second one in)
// plans as if it would learn nothing, and stops blind or walks forever.
TEST(LightDarkPlanner, WideningReachesTheOriginAndStopsWhereIgnoringObservationsDoesNot) {
  std::shared_ptr<const Model> m = LoadLightDark();
  ASSERT_NE(m, nullptr);
  constexpr int kEpisodes = 20;
  PlannerOptions widened;
  double widened_return = 0;
  const double widened_home = HomeShare(m, widened, kEpisodes, 2000, &widened_return);
  PlannerOptions blind;
  blind.k_observation = 1e9;  // every observation a child of its own, as POMCP
  blind.alpha_observation = 1;
  double blind_return = 0;
  const double blind_home = HomeShare(m, blind, kEpisodes, 2000, &blind_return);
  std::printf("home: widened %.2f (return %.2f), blind %.2f (return %.2f)\n", widened_home,
              widened_return, blind_home, blind_return);
  EXPECT_GE(widened_home, 0.75);
  EXPECT_GE(widened_return, 30);
  EXPECT_LE(blind_home, widened_home - 0.3);
}

}  // namespace
}  // namespace pomcpe
