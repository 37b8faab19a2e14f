// Copyright 2026 The pomcpe Authors.
//
// The example Sub Hunt plugin (examples/plugins/sub_hunt), loaded as a server
// loads it, held to facts derived by hand from SubHunt.jl's definition: the
// start, our moves and the enemy's, the ping and the engagement, the escape,
// the sonar's beams and densities, and the fully observed rollout.

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "domains/registry.h"
#include "experiment/runner.h"
#include "planner/planner.h"
#include "tests/plugin_domain.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

enum { kNorth = 0, kEast, kSouth, kWest, kPing, kEngage };
enum Goal { kToNorth = 0, kToEast, kToSouth, kToWest };

std::shared_ptr<const Model> LoadSubHunt(const std::string& params = "") {
  return LoadPluginDomain(SUB_HUNT_PLUGIN, "sub_hunt", params);
}

// The state of the default 20 x 20 grid, found by its name so that the test
// does not assume the encoding beyond its documented size.
State At(int ox, int oy, int tx, int ty, Goal goal, bool aware) {
  // Documented order: own x, own y, enemy x, enemy y (1-based), goal, aware.
  State i = static_cast<State>(ox - 1);
  i = i * 20 + static_cast<State>(oy - 1);
  i = i * 20 + static_cast<State>(tx - 1);
  i = i * 20 + static_cast<State>(ty - 1);
  return (i * 4 + goal) * 2 + (aware ? 1 : 0);
}

TEST(SubHuntPlugin, ItsSpacesAndRewardsAreTheSources) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->num_actions(), 6);
  EXPECT_EQ(m->observation_dimensions(), 8);
  EXPECT_EQ(m->num_observations(), 0);
  EXPECT_EQ(m->num_states(), 8 * 20 * 20 * 20 * 20 + 1);
  EXPECT_EQ(m->discount(), 0.99);
  EXPECT_EQ(m->min_reward(), 0);
  EXPECT_EQ(m->max_reward(), 100);
  EXPECT_EQ(m->ActionName(kPing), "ping");
  EXPECT_EQ(m->ActionName(kEngage), "engage");
  EXPECT_EQ(m->StateToString(At(10, 10, 3, 1, kToNorth, false)),
            "own (10,10), enemy (3,1) heading north");
  EXPECT_FALSE(MakeModel("sub_hunt", "size=5").ok());
}

TEST(SubHuntPlugin, TheEnemyStartsOnTheEdgeFarFromItsGoalAndWeInTheMiddle) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  Rng rng(2);
  std::map<std::string, int> goals;
  for (int i = 0; i < 8000; ++i) {
    const std::string s = m->StateToString(m->SampleInitialState(rng));
    ASSERT_THAT(s, testing::StartsWith("own (10,10), enemy ("));
    ASSERT_THAT(s, testing::Not(testing::HasSubstr("aware")));
    int x = 0, y = 0;
    char heading[8] = {};
    ASSERT_EQ(std::sscanf(s.c_str(), "own (10,10), enemy (%d,%d) heading %7s", &x, &y, heading), 3);
    const std::string goal = heading;
    ++goals[goal];
    if (goal == "north") {
      EXPECT_EQ(y, 1) << s;
    } else if (goal == "south") {
      EXPECT_EQ(y, 20) << s;
    } else if (goal == "east") {
      EXPECT_EQ(x, 1) << s;
    } else {
      EXPECT_EQ(x, 20) << s;
    }
  }
  for (const char* g : {"north", "east", "south", "west"}) EXPECT_NEAR(goals[g], 2000, 180) << g;
}

TEST(SubHuntPlugin, WeMoveThreeCellsAndTheEnemyTwoAheadOrOneAheadAndOneAside) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  Rng rng(3);
  // Heading north from (5, 5): (5, 7) half the time, (4, 6) (its left,
  // west) and (6, 6) a quarter each; we go north from (10, 10) to (10, 13).
  std::map<State, int> seen;
  constexpr int kDraws = 20'000;
  for (int i = 0; i < kDraws; ++i) {
    const StepResult r = m->Step(At(10, 10, 5, 5, kToNorth, false), kNorth, rng);
    EXPECT_EQ(r.reward, 0);
    EXPECT_FALSE(r.terminal);
    ++seen[r.next];
  }
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_NEAR(seen[At(10, 13, 5, 7, kToNorth, false)], kDraws / 2, 300);
  EXPECT_NEAR(seen[At(10, 13, 4, 6, kToNorth, false)], kDraws / 4, 260);
  EXPECT_NEAR(seen[At(10, 13, 6, 6, kToNorth, false)], kDraws / 4, 260);
  // Clamped at the walls, ours and the enemy's: east from (19, 2), the
  // enemy heading west along x = 1 ... from (2, 1): ahead to (1, 1) (its
  // goal edge: it escapes, the episode ends with nothing).
  for (int i = 0; i < 200; ++i) {
    const StepResult r = m->Step(At(19, 2, 2, 1, kToWest, false), kEast, rng);
    EXPECT_THAT(m->StateToString(r.next), testing::StartsWith("own (20,2), enemy (1,"));
    EXPECT_TRUE(r.terminal);
    EXPECT_EQ(r.outcome, Outcome::kFailure);
    EXPECT_TRUE(m->IsTerminal(r.next));
  }
  // A ping leaves us where we are and makes the enemy aware.
  const StepResult pinged = m->Step(At(10, 10, 5, 5, kToEast, false), kPing, rng);
  EXPECT_THAT(m->StateToString(pinged.next), testing::StartsWith("own (10,10), enemy ("));
  EXPECT_THAT(m->StateToString(pinged.next), testing::EndsWith("heading east, aware"));
}

TEST(SubHuntPlugin, EngagingWithinTwoSinksAnUnawareEnemyAndAnAwareOneSixTimesInTen) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  Rng rng(4);
  // (11, 11) is sqrt(2) from (10, 10): in range.
  for (int i = 0; i < 100; ++i) {
    const StepResult r = m->Step(At(10, 10, 11, 11, kToNorth, false), kEngage, rng);
    ASSERT_EQ(r.reward, 100);
    ASSERT_TRUE(r.terminal);
    ASSERT_EQ(r.outcome, Outcome::kSuccess);
    ASSERT_EQ(m->StateToString(r.next), "sunk");
  }
  int sunk = 0;
  constexpr int kDraws = 10'000;
  for (int i = 0; i < kDraws; ++i) {
    sunk += m->Step(At(10, 10, 11, 11, kToNorth, true), kEngage, rng).reward == 100;
  }
  EXPECT_NEAR(sunk, 0.6 * kDraws, 200);  // 4 standard deviations
  // (12, 11) is sqrt(5) away: out of range, no kill, the enemy moves on.
  for (int i = 0; i < 100; ++i) {
    const StepResult r = m->Step(At(10, 10, 12, 11, kToNorth, false), kEngage, rng);
    ASSERT_EQ(r.reward, 0);
    ASSERT_FALSE(r.terminal);
  }
}

TEST(SubHuntPlugin, TheSonarsDensityFollowsTheBeamsAndTheirNoise) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  // After a ping with the enemy 3 cells east (bearing 0: beam 8) the beam
  // reads Normal(3, 0.5) and the seven others Normal(20, 0.5).
  double o[8] = {20, 20, 20, 20, 20, 20, 20, 3};
  const State east3 = At(10, 10, 13, 10, kToNorth, true);
  EXPECT_NEAR(m->ObservationDensity(east3, kPing, o), std::pow(GaussianDensity(0, 0, 0.5), 8), 1e-12);
  o[7] = 3.5;
  EXPECT_NEAR(m->ObservationDensity(east3, kPing, o),
              std::pow(GaussianDensity(0, 0, 0.5), 7) * GaussianDensity(3.5, 3, 0.5), 1e-12);
  // Bearing 90 degrees (3 north) is beam 2: (45, 90].
  double north[8] = {20, 3, 20, 20, 20, 20, 20, 20};
  EXPECT_NEAR(m->ObservationDensity(At(10, 10, 10, 13, kToNorth, true), kPing, north),
              std::pow(GaussianDensity(0, 0, 0.5), 8), 1e-12);
  // Passively within 3.0: (12, 11) is sqrt(5) away at 26.6 degrees, beam 1,
  // Normal(sqrt 5, 0.5); the others Normal(3, 5).
  double near[8] = {2.0, 1, 2, 3, 4, 5, 6, 7};
  double want = GaussianDensity(2.0, std::sqrt(5.0), 0.5);
  for (int b = 1; b < 8; ++b) want *= GaussianDensity(near[b], 3, 5);
  EXPECT_NEAR(m->ObservationDensity(At(10, 10, 12, 11, kToNorth, false), kNorth, near), want,
              1e-15);
  // Further than 3.0: every beam Normal(3, 5), wherever the enemy is.
  double far[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  double all = 1;
  for (double v : far) all *= GaussianDensity(v, 3, 5);
  EXPECT_NEAR(m->ObservationDensity(At(10, 10, 15, 15, kToNorth, false), kNorth, far), all, 1e-18);
  EXPECT_NEAR(m->ObservationDensity(At(1, 1, 20, 20, kToSouth, true), kWest, far), all, 1e-18);
}

TEST(SubHuntPlugin, ObservationsAreDrawnFromThatDensity) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  Rng rng(6);
  // A ping from (10, 10) at an enemy at (10, 16) heading south: it ends at
  // (10, 14) (1/2: bearing 90 degrees, beam 2, distance 4), (11, 15) (1/4:
  // 78.7 degrees, beam 2, sqrt 26) or (9, 15) (1/4: 101.3 degrees, beam 3,
  // sqrt 26); a beam without the enemy reads about 20.
  double sum_beam2 = 0, sum_beam3 = 0, sum_others = 0;
  constexpr int kDraws = 8000;
  for (int i = 0; i < kDraws; ++i) {
    double o[8];
    m->StepObserving(At(10, 10, 10, 16, kToSouth, false), kPing, rng, o);
    sum_beam2 += o[1];
    sum_beam3 += o[2];
    for (int b : {0, 3, 4, 5, 6, 7}) sum_others += o[b];
  }
  const double root26 = std::sqrt(26.0);
  // Beam 2: 0.5 * 4 + 0.25 * sqrt 26 + 0.25 * 20 = 8.27, standard deviation
  // 6.8: within 0.31 (four standard errors). Beam 3: 0.75 * 20 + 0.25 sqrt
  // 26 = 16.27, deviation 6.5: within 0.29.
  EXPECT_NEAR(sum_beam2 / kDraws, 0.5 * 4 + 0.25 * root26 + 0.25 * 20, 0.31);
  EXPECT_NEAR(sum_beam3 / kDraws, 0.75 * 20 + 0.25 * root26, 0.29);
  EXPECT_NEAR(sum_others / (6 * kDraws), 20, 0.01);
}

TEST(SubHuntPlugin, TheFullyObservedRolloutChasesAndEngages) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  ASSERT_TRUE(m->has_rollout_policy());
  Rng rng(7);
  // In range and unaware: engage, 100 at once.
  Model::RolloutReturn r = m->Rollout(At(10, 10, 11, 11, kToNorth, false), 0, 100, 0.99, rng);
  EXPECT_EQ(r.value, 100);
  EXPECT_EQ(r.steps, 1);
  // Four south of us, heading south: it ends at (10, 12), (11, 13) or (9,
  // 13), each within 1 of (10, 13): north, then engage: 0.99 * 100.
  for (int i = 0; i < 20; ++i) {
    r = m->Rollout(At(10, 10, 10, 14, kToSouth, false), 0, 100, 0.99, rng);
    EXPECT_NEAR(r.value, 99, 1e-12);
    EXPECT_EQ(r.steps, 2);
  }
  // Out of reach one row before its goal: it escapes whatever we do.
  r = m->Rollout(At(1, 1, 10, 19, kToNorth, false), 0, 100, 0.99, rng);
  EXPECT_EQ(r.value, 0);
  EXPECT_EQ(r.steps, 1);
  EXPECT_FALSE(LoadSubHunt("rollout=random")->has_rollout_policy());
}

// Planning: at 3 000 simulations a step, with the exploration constant and
// widening of the source's POMCPOW runs (c 17, k_o 6, alpha_o 1/100), the
// widened search sinks the enemy in more episodes than a search that gives
// every reading a child of its own (and so learns from none below the root).
TEST(SubHuntPlanner, WideningSinksTheEnemyMoreOftenThanIgnoringTheReadings) {
  std::shared_ptr<const Model> m = LoadSubHunt();
  ASSERT_NE(m, nullptr);
  auto sunk = [&](const PlannerOptions& base) {
    int count = 0;
    for (int i = 0; i < 40; ++i) {
      PlannerOptions o = base;
      o.seed = PlannerSeed(2028, i);
      absl::StatusOr<EpisodeResult> r =
          RunEpisode(m, o, 3000, absl::ZeroDuration(), 100, WorldSeed(2028, i));
      EXPECT_TRUE(r.ok()) << r.status();
      if (r.ok()) count += r->successes;
    }
    return count;
  };
  PlannerOptions widened;
  widened.c = 17;
  widened.k_observation = 6;
  widened.alpha_observation = 0.01;
  PlannerOptions blind;
  blind.c = 17;
  blind.k_observation = 1e9;
  blind.alpha_observation = 1;
  const int with = sunk(widened), without = sunk(blind);
  std::printf("sunk in 40 episodes: widened %d, every reading its own child %d\n", with, without);
  EXPECT_GE(with, 18);
  EXPECT_GE(with, without + 8);
}

}  // namespace
}  // namespace pomcpe
