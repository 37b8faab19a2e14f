// Copyright 2026 The pomcpe Authors.
//
// Statistical tests with fixed seeds: margins wide enough for honest noise,
// narrow enough that a broken planner fails.

#include <string>

#include "experiment/runner.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

TEST(Statistical, PomcpOnTigerBeatsListeningForeverAndOpeningAtRandom) {
  ExperimentConfig c;
  c.domain = "tiger";
  c.params = "rollout=random";
  c.planner.algorithm = Algorithm::kPomcp;
  // With random rollouts Tiger's returns span far more than its one-step
  // reward range, so c = 110 explores too little; 200 is the best of a
  // small grid (docs/pomcpe.md).
  c.planner.c = 200;
  c.episodes = 40;
  c.max_steps = 30;
  c.sims_per_step = 2000;
  auto s = RunExperiment(c);
  ASSERT_TRUE(s.ok()) << s.status();
  // Baselines over 30 steps at gamma 0.95: always listening earns
  // -(1 - 0.95^30) / 0.05 = -15.7; opening a random door every step earns
  // -45 per step, -354 discounted.
  EXPECT_GT(s->mean_discounted() - 3 * s->se_discounted(), -15.7) << ToJson(*s);
  EXPECT_GT(s->success_rate(), 0.8) << ToJson(*s);
}

TEST(Statistical, PomcpeWithTigersDefaultRolloutOpensTheRightDoorWhereRandomRolloutsDoNot) {
  // Tiger's default rollout is the MDP's (open the door without the tiger):
  // no noise from random door openings in the leaf values, so the default
  // c = 110 serves. With rollout=random the same search scores about -34,
  // with a standard error of 11, here. A listen costs 1 and a wrong door
  // 100, so a planner that opened doors blind would be far below 0.
  ExperimentConfig c;
  c.domain = "tiger";
  c.planner.leaf_value = LeafValue::kRollout;
  c.episodes = 40;
  c.max_steps = 30;
  c.sims_per_step = 2000;
  c.seed = 3;
  auto s = RunExperiment(c);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_GT(s->mean_discounted() - 2 * s->se_discounted(), 0.0) << ToJson(*s);
  EXPECT_GT(s->success_rate(), 0.95) << ToJson(*s);
}

TEST(Statistical, WithRolloutsPomcpeReachesTheStarWherePomcpDoesNot) {
  // The thesis's claim, on the leaf value it was made with.
  ExperimentConfig c;
  c.domain = "long_hallway";
  c.params = "k1=1,k2=1";
  c.episodes = 30;
  c.max_steps = 60;
  c.sims_per_step = 3000;
  c.planner.leaf_value = LeafValue::kRollout;
  auto pomcpe = RunExperiment(c);
  ASSERT_TRUE(pomcpe.ok()) << pomcpe.status();
  c.planner.algorithm = Algorithm::kPomcp;
  auto pomcp = RunExperiment(c);
  ASSERT_TRUE(pomcp.ok()) << pomcp.status();
  EXPECT_GE(pomcpe->success_rate(), 0.9) << ToJson(*pomcpe);
  EXPECT_LE(pomcp->success_rate(), 0.75) << ToJson(*pomcp);
  EXPECT_GT(pomcpe->mean_discounted(), pomcp->mean_discounted() + 20);
}

TEST(Statistical, WithDefaultsBothPlannersPlayLongHallwayOptimally) {
  // The default leaf value (auto: the belief bound on this small model)
  // makes the information visible to both: 44.8432 is the optimum from A
  // (go back through F, then to the star).
  for (const Algorithm algorithm : {Algorithm::kPomcp, Algorithm::kPomcpe}) {
    ExperimentConfig c;
    c.domain = "long_hallway";
    c.params = "k1=1,k2=1";
    c.episodes = 20;
    c.max_steps = 60;
    c.sims_per_step = 3000;
    c.planner.algorithm = algorithm;
    auto s = RunExperiment(c);
    ASSERT_TRUE(s.ok()) << s.status();
    EXPECT_EQ(s->leaf_value(), "belief_bound");
    EXPECT_EQ(s->success_rate(), 1.0) << ToJson(*s);
    EXPECT_GE(s->mean_discounted(), 0.97 * 44.8432) << ToJson(*s);
  }
}

TEST(Statistical, PomcpOnTheTiger95FileUsesTheObservationsAndStaysBelowTheOptimum) {
  // models/SOURCES.md: SARSOP bounds 19.3711 / 19.3721 on the discounted
  // return from the start belief; 90 steps leave 0.95^90 < 1 % of it out.
  // Listening forever earns -20 and opening a door blindly -45 a time, so
  // a planner that ignores what it hears scores below 0 (POMCP with random
  // rollouts: about -39 here): the search, with its default leaves (auto:
  // the belief bound on this model), must score above 0 by three standard
  // errors, and no more than SARSOP's upper bound within three.
  ExperimentConfig c;
  c.domain = "pomdp_file";
  c.params = std::string("path=") + POMCPE_MODELS_DIR + "/tiger.95.pomdp";
  c.planner.algorithm = Algorithm::kPomcp;
  c.episodes = 100;
  c.max_steps = 90;
  c.sims_per_step = 1000;
  auto s = RunExperiment(c);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->leaf_value(), "belief_bound");
  EXPECT_GT(s->mean_discounted() - 3 * s->se_discounted(), 0.0) << ToJson(*s);
  EXPECT_LT(s->mean_discounted() - 3 * s->se_discounted(), 19.3721) << ToJson(*s);
}

}  // namespace
}  // namespace pomcpe
