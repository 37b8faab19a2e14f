// Copyright 2026 The pomcpe Authors.
//
// A planner without its tree (planner/checkpoint.cc): a restored planner
// holds the same belief particle for particle and makes the same next search
// as the original after DiscardTree; the two halves of Advance change nothing
// until the second; a checkpoint that the model cannot have made is refused.

#include <memory>
#include <vector>

#include "domains/rocksample.h"
#include "domains/tiger.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "tests/planner_testing.h"

namespace pomcpe {
namespace {

bool SameCheckpoint(const RootCheckpoint& a, const RootCheckpoint& b) {
  if (a.particles.size() != b.particles.size() || a.memory != b.memory || a.rng != b.rng) {
    return false;
  }
  for (size_t i = 0; i < a.particles.size(); ++i) {
    if (a.particles[i].state != b.particles[i].state ||
        a.particles[i].count != b.particles[i].count) {
      return false;
    }
  }
  return true;
}

void ExpectSamePlan(const PlanResult& a, const PlanResult& b) {
  EXPECT_EQ(a.best_action, b.best_action);
  EXPECT_EQ(a.simulations, b.simulations);
  EXPECT_EQ(a.model_steps, b.model_steps);
  EXPECT_EQ(a.nodes, b.nodes);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (size_t i = 0; i < a.actions.size(); ++i) {
    EXPECT_EQ(a.actions[i].visits, b.actions[i].visits) << "action " << i;
    EXPECT_EQ(a.actions[i].q, b.actions[i].q) << "action " << i;
    EXPECT_EQ(a.actions[i].dh, b.actions[i].dh) << "action " << i;
  }
}

// Plays `steps` real steps: plan, act in a world of its own, advance.
void Play(Planner& planner, int steps, uint64_t world_seed) {
  const Model& model = planner.model();
  Rng world(world_seed);
  State s = model.SampleInitialState(world);
  for (int i = 0; i < steps && !planner.terminal(); ++i) {
    absl::StatusOr<PlanResult> r = planner.Plan(Sims(800));
    ASSERT_TRUE(r.ok()) << r.status();
    const StepResult step = model.Step(s, r->best_action, world);
    ASSERT_TRUE(planner.Advance(r->best_action, step.observation).ok());
    if (step.terminal) break;
    s = step.next;
  }
}

std::shared_ptr<const Model> RockSample78() {
  auto rs = RockSample::Create(7, 8);
  EXPECT_TRUE(rs.ok());
  return std::make_shared<RockSample>(*std::move(rs));
}

class CheckpointOfEachKind : public ::testing::TestWithParam<std::pair<Algorithm, int>> {};

TEST_P(CheckpointOfEachKind, RestoredPlannerSearchesAsTheOriginalAfterDiscardTree) {
  PlannerOptions o;
  o.algorithm = GetParam().first;
  o.search_threads = GetParam().second;
  o.seed = 5;
  // RockSample keeps rollout memory at the root: the checkpoint must too.
  std::shared_ptr<const Model> model = RockSample78();
  auto original = MakePlanner(model, o);
  Play(*original, 3, 99);
  const RootCheckpoint saved = original->Checkpoint();
  ASSERT_FALSE(saved.particles.empty());

  // Another planner with the same options (as a session restored from its
  // CreateSession) but another history, so nothing matches by accident,
  // continues from the checkpoint.
  auto restored = MakePlanner(model, o);
  Play(*restored, 1, 1234);
  ASSERT_TRUE(restored->Restore(saved, 3).ok());
  EXPECT_TRUE(SameCheckpoint(restored->Checkpoint(), saved));
  EXPECT_EQ(restored->node_count(), o.search_threads);  // one root per tree, nothing else

  original->DiscardTree(3);
  EXPECT_TRUE(SameCheckpoint(original->Checkpoint(), saved));
  // The stream reseeds only the other trees; the first one's generator is the
  // checkpoint's.
  for (int round = 0; round < 2; ++round) {
    absl::StatusOr<PlanResult> a = original->Plan(Sims(2000));
    absl::StatusOr<PlanResult> b = restored->Plan(Sims(2000));
    ASSERT_TRUE(a.ok() && b.ok());
    ExpectSamePlan(*a, *b);
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, CheckpointOfEachKind,
                         ::testing::Values(std::pair{Algorithm::kPomcp, 1},
                                           std::pair{Algorithm::kPomcpe, 1},
                                           std::pair{Algorithm::kPomcpe, 2}));

TEST(Checkpoint, TheTreeMattersSoDiscardingItChangesTheNextSearch) {
  // Guards the test above against a Plan that ignores the tree: with the
  // kept subtree the next search is another one.
  PlannerOptions o;
  o.seed = 5;
  auto model = std::make_shared<Tiger>();
  auto kept = MakePlanner(model, o), discarded = MakePlanner(model, o);
  Play(*kept, 2, 3);
  Play(*discarded, 2, 3);
  ASSERT_TRUE(SameCheckpoint(kept->Checkpoint(), discarded->Checkpoint()));
  discarded->DiscardTree(2);
  absl::StatusOr<PlanResult> a = kept->Plan(Sims(500));
  absl::StatusOr<PlanResult> b = discarded->Plan(Sims(500));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(a->nodes, b->nodes);
}

TEST(Checkpoint, PrepareAdvanceChangesNothingAndCommitIsAdvance) {
  PlannerOptions o;
  o.seed = 9;
  auto model = std::make_shared<Tiger>();
  auto one = MakePlanner(model, o), two = MakePlanner(model, o);
  ASSERT_TRUE(one->Plan(Sims(1000)).ok());
  ASSERT_TRUE(two->Plan(Sims(1000)).ok());
  const RootCheckpoint before = two->Checkpoint();
  const int64_t nodes = two->node_count();
  absl::StatusOr<PendingAdvance> pending = two->PrepareAdvance(Tiger::kListen, 0);
  ASSERT_TRUE(pending.ok()) << pending.status();
  EXPECT_TRUE(SameCheckpoint(two->Checkpoint(), before));
  EXPECT_EQ(two->node_count(), nodes);
  const RootCheckpoint planned = pending->Checkpoint();
  const bool ends = pending->terminal;

  ASSERT_TRUE(one->Advance(Tiger::kListen, 0).ok());
  two->CommitAdvance(*std::move(pending));
  EXPECT_TRUE(SameCheckpoint(one->Checkpoint(), planned));
  EXPECT_TRUE(SameCheckpoint(two->Checkpoint(), planned));
  EXPECT_EQ(one->node_count(), two->node_count());
  EXPECT_EQ(two->terminal(), ends);
}

TEST(Checkpoint, RefusesWhatTheModelCannotHaveMadeAndChangesNothing) {
  PlannerOptions o;
  auto model = std::make_shared<Tiger>();
  auto planner = MakePlanner(model, o);
  const RootCheckpoint good = planner->Checkpoint();
  std::vector<RootCheckpoint> bad(6, good);
  bad[0].particles.clear();
  bad[1].particles[0].count = 0;
  bad[2].particles[0].state = 2;  // Tiger has states 0 and 1
  bad[3].particles.push_back(bad[3].particles[0]);
  bad[4].rng = {0, 0, 0, 0};
  bad[5].particles[0].count = 20'000'000;
  for (size_t i = 0; i < bad.size(); ++i) {
    absl::Status s = planner->Restore(bad[i], 1);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << i << ": " << s;
    EXPECT_TRUE(SameCheckpoint(planner->Checkpoint(), good)) << i;
  }
  auto rs = RockSample78();
  auto rock_planner = MakePlanner(rs, o);
  RootCheckpoint off_grid = rock_planner->Checkpoint();
  off_grid.particles[0].state = 9;  // x = 9 on a 7-wide grid
  EXPECT_EQ(rock_planner->Restore(off_grid, 1).code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace pomcpe
