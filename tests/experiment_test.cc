// Copyright 2026 The pomcpe Authors.

#include "experiment/runner.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "domains/registry.h"
#include "experiment/progress.h"
#include "port/provenance.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

ExperimentConfig Small() {
  ExperimentConfig c;
  c.domain = "long_hallway";
  c.episodes = 6;
  c.sims_per_step = 300;
  c.max_steps = 40;
  return c;
}

TEST(Experiment, ResultsDoNotDependOnTheThreadCount) {
  ExperimentConfig one = Small(), two = Small();
  one.threads = 1;
  two.threads = 3;
  auto a = RunExperiment(one), b = RunExperiment(two);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->mean_discounted(), b->mean_discounted());
  EXPECT_EQ(a->mean_steps(), b->mean_steps());
  EXPECT_EQ(a->success_rate(), b->success_rate());
}

TEST(Experiment, JsonHasTheDocumentedKeys) {
  auto s = RunExperiment(Small());
  ASSERT_TRUE(s.ok());
  const std::string json = ToJson(*s);
  for (const char* key : {"domain", "params", "algorithm", "c", "e", "k_threshold",
                          "entropy_discount", "episodes", "mean_discounted", "se_discounted",
                          "mean_cumulative", "se_cumulative", "success_rate", "mean_steps",
                          "sims_per_sec", "mean_sims_per_step"}) {
    EXPECT_THAT(json, HasSubstr(absl::StrCat("\"", key, "\":"))) << key;
  }
  EXPECT_EQ(s->episodes(), 6);
  EXPECT_EQ(s->mean_sims_per_step(), 300);
}

// The summary echoes what the episodes ran with, defaults resolved as the
// planner resolves them: Long Hallway's reward range is 200, and its 88
// states take the bound under `auto`, where POMCPe's e is 0 and the
// recommendation argmax Q; with rollouts e is R / 4 and the visits decide.
TEST(Experiment, SummaryReportsTheDefaultsThePlannerResolved) {
  ExperimentConfig config = Small();
  config.episodes = 1;
  auto automatic = RunExperiment(config);
  ASSERT_TRUE(automatic.ok()) << automatic.status();
  EXPECT_EQ(automatic->leaf_value(), "belief_bound");
  EXPECT_EQ(automatic->c(), 200);
  EXPECT_EQ(automatic->e(), 0);
  EXPECT_EQ(automatic->recommendation(), "q");
  config.planner.leaf_value = LeafValue::kRollout;
  auto rollout = RunExperiment(config);
  ASSERT_TRUE(rollout.ok()) << rollout.status();
  EXPECT_EQ(rollout->leaf_value(), "rollout");
  EXPECT_EQ(rollout->e(), 50);
  EXPECT_EQ(rollout->recommendation(), "visits");
  EXPECT_TRUE(rollout->entropy_cap());
  config.planner.algorithm = Algorithm::kPomcp;
  auto pomcp = RunExperiment(config);
  ASSERT_TRUE(pomcp.ok()) << pomcp.status();
  EXPECT_EQ(pomcp->e(), 0);
  EXPECT_EQ(pomcp->recommendation(), "q");
  EXPECT_FALSE(pomcp->entropy_cap());  // no entropy term to cap
}

TEST(Experiment, EveryResultLineSaysWhichBuildAndMachineMadeIt) {
  auto s = RunExperiment(Small());
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->commit(), BuildCommit());
  EXPECT_FALSE(s->commit().empty());
  EXPECT_FALSE(s->host().empty());
  EXPECT_GE(s->cpus(), 1);
  // RFC 3339, UTC, to the second: 2026-12-17T00:33:16Z.
  EXPECT_THAT(s->date(), ::testing::MatchesRegex("20[0-9][0-9]-[01][0-9]-[0-3][0-9]T"
                                                 "[0-2][0-9]:[0-5][0-9]:[0-6][0-9]Z"));
  EXPECT_EQ(s->search_threads(), 1);
  EXPECT_EQ(s->parallel_search(), "root_trees");
}

TEST(Experiment, TraceReplaysTheSameEpisodeAsAFullRun) {
  ExperimentConfig c = Small();
  c.episodes = 3;
  std::ostringstream trace;
  auto traced = TraceEpisode(c, 2, trace);
  ASSERT_TRUE(traced.ok());
  const std::string text = trace.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), traced->steps);
  EXPECT_THAT(text, HasSubstr("visits: wait="));
  c.episodes = 1;
  c.seed = 1;
  // Episode 2 alone is not a run of its own; compare against episode 0.
  auto first = TraceEpisode(c, 0, trace);
  auto run = RunExperiment(c);
  ASSERT_TRUE(first.ok() && run.ok());
  EXPECT_EQ(first->discounted, run->mean_discounted());
}

TEST(Experiment, GridExpandsEveryCombinationInOrder) {
  auto configs = ExpandGrid(Small(), "c=10,20;e=0,100,500");
  ASSERT_TRUE(configs.ok());
  ASSERT_EQ(configs->size(), 6u);
  EXPECT_EQ((*configs)[0].planner.c, 10);
  EXPECT_EQ((*configs)[0].planner.e, 0);
  EXPECT_EQ((*configs)[5].planner.c, 20);
  EXPECT_EQ((*configs)[5].planner.e, 500);
  EXPECT_FALSE(ExpandGrid(Small(), "c").ok());
  EXPECT_THAT(ExpandGrid(Small(), "z=1").status().message(), HasSubstr("unknown option"));
}

TEST(Experiment, OptionsRejectBadValues) {
  ExperimentConfig c = Small();
  EXPECT_FALSE(SetOption("algorithm", "mcts", &c).ok());
  EXPECT_FALSE(SetOption("c", "abc", &c).ok());
  EXPECT_FALSE(SetOption("entropy_decay", "fast", &c).ok());
  EXPECT_TRUE(SetOption("entropy_decay", "ucb", &c).ok());
  EXPECT_EQ(c.planner.entropy_decay, EntropyDecay::kUcb);
  // POMCP has no variant: choosing it resets the recommendation to argmax Q.
  EXPECT_TRUE(SetOption("algorithm", "pomcp", &c).ok());
  EXPECT_TRUE(SetOption("variant", "default", &c).ok());
  EXPECT_EQ(c.variant, "");
  c.episodes = 0;
  EXPECT_EQ(RunExperiment(c).status().code(), absl::StatusCode::kInvalidArgument);
  c = Small();
  c.domain = "nope";
  EXPECT_EQ(RunExperiment(c).status().code(), absl::StatusCode::kNotFound);
}

TEST(Experiment, AGridCanSweepTheBudgetAndTheSearchThreads) {
  auto grid = ExpandGrid(Small(), "sims_per_step=100,1000;time_per_step_ms=0,2.5;"
                                   "search_threads=2;parallel_search=shared_tree");
  ASSERT_TRUE(grid.ok()) << grid.status();
  ASSERT_EQ(grid->size(), 4u);
  EXPECT_EQ((*grid)[0].sims_per_step, 100);
  EXPECT_EQ((*grid)[1].time_per_step, absl::Microseconds(2500));
  EXPECT_EQ((*grid)[3].sims_per_step, 1000);
  EXPECT_EQ((*grid)[3].planner.search_threads, 2);
  EXPECT_EQ((*grid)[3].planner.parallel_search, ParallelSearch::kSharedTree);
  ExperimentConfig c = Small();
  EXPECT_FALSE(SetOption("sims_per_step", "-1", &c).ok());
  EXPECT_FALSE(SetOption("time_per_step_ms", "nan", &c).ok());
  EXPECT_FALSE(SetOption("parallel_search", "forest", &c).ok());
}

TEST(Experiment, SuccessRateCountsEventsAndEpisodesCutShort) {
  EpisodeResult tiger;
  tiger.successes = 3;
  tiger.failures = 1;
  tiger.hit_step_limit = true;  // Tiger has no terminal states: not a failure
  ExperimentConfig config;
  EXPECT_DOUBLE_EQ(Summarize(config, **MakeModel("tiger", ""), {tiger}, 1).success_rate(), 0.75);
  EpisodeResult star, lost;
  star.successes = 1;
  lost.hit_step_limit = true;  // Long Hallway: an episode that never ended failed
  EXPECT_DOUBLE_EQ(
      Summarize(config, **MakeModel("long_hallway", ""), {star, lost}, 1).success_rate(), 0.5);
}

// What the progress line shows on a terminal, and that it shows nothing
// when the output is not one.
std::string ProgressText(bool terminal) {
  std::FILE* out = std::tmpfile();
  ProgressBar bar("episodes", 4, out, terminal);
  EpisodeResult a, b;
  a.discounted = 10;
  b.discounted = 20;
  bar.Finished(1, a);
  bar.Finished(2, b);
  std::fflush(out);
  std::rewind(out);
  std::string text;
  for (int c; (c = std::fgetc(out)) != EOF;) text.push_back(static_cast<char>(c));
  std::fclose(out);
  return text;
}

TEST(Progress, ATerminalSeesEpisodesTheMeanSoFarAndTheTimeLeftAndAPipeNothing) {
  const std::string shown = ProgressText(true);
  EXPECT_THAT(shown, ::testing::HasSubstr("episodes [###############...............] 2/4"));
  EXPECT_THAT(shown, ::testing::HasSubstr("mean 15.00"));
  EXPECT_THAT(shown, ::testing::HasSubstr("ETA "));
  EXPECT_EQ(ProgressText(false), "");
}

}  // namespace
}  // namespace pomcpe
