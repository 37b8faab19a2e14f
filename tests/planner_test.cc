// Copyright 2026 The pomcpe Authors.
//
// Contracts of planner/planner.h: equivalence of POMCPe at e = 0 with POMCP,
// reproducibility, tree reuse, failed calls that change nothing, budgets.

#include "planner/planner.h"
#include "tests/planner_testing.h"

#include <atomic>
#include <thread>

#include "domains/long_hallway.h"
#include "domains/rocksample.h"
#include "domains/tiger.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;
using LH = LongHallway;

std::shared_ptr<const Model> Hallway(int k = 1, bool at_e = false) {
  return std::make_shared<LongHallway>(k, k, at_e);
}

void ExpectSameStats(const PlanResult& a, const PlanResult& b) {
  ASSERT_EQ(a.actions.size(), b.actions.size());
  EXPECT_EQ(a.best_action, b.best_action);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.model_steps, b.model_steps);
  for (size_t i = 0; i < a.actions.size(); ++i) {
    EXPECT_EQ(a.actions[i].visits, b.actions[i].visits) << "action " << i;
    EXPECT_EQ(a.actions[i].q, b.actions[i].q) << "action " << i;
  }
}

// Plays `steps` real steps in one world (seeded `world_seed`), both planners
// advanced by p's action, and expects each Plan of `simulations` to give q
// the same statistics as p.
void ExpectSameSearches(const std::shared_ptr<const Model>& model, std::unique_ptr<Planner> p,
                        std::unique_ptr<Planner> q, int steps, int64_t simulations,
                        uint64_t world_seed) {
  Rng world(world_seed);
  State s = model->SampleInitialState(world);
  for (int step = 0; step < steps; ++step) {
    auto a = p->Plan(Sims(simulations)), b = q->Plan(Sims(simulations));
    ASSERT_TRUE(a.ok() && b.ok());
    ExpectSameStats(*a, *b);
    const StepResult r = model->Step(s, a->best_action, world);
    if (r.terminal) break;
    ASSERT_TRUE(p->Advance(a->best_action, r.observation).ok());
    ASSERT_TRUE(q->Advance(a->best_action, r.observation).ok());
    s = r.next;
  }
}

TEST(Planner, PomcpeWithZeroEntropyWeightBuildsTheSameTreeAsPomcp) {
  for (auto model : {Hallway(), std::shared_ptr<const Model>(std::make_shared<Tiger>()),
                     std::shared_ptr<const Model>(
                         std::make_shared<RockSample>(*RockSample::Create(7, 8)))}) {
    PlannerOptions pomcp;
    pomcp.algorithm = Algorithm::kPomcp;
    pomcp.seed = 7;
    pomcp.c = 60;  // the default c differs between the two algorithms
    PlannerOptions pomcpe = pomcp;
    pomcpe.algorithm = Algorithm::kPomcpe;
    pomcpe.e = 0;
    pomcpe.recommendation = Recommendation::kQ;
    ExpectSameSearches(model, MakePlanner(model, pomcp), MakePlanner(model, pomcpe),
                       /*steps=*/5, /*simulations=*/2000, /*world_seed=*/3);
  }
}

// What DefaultEntropyWeight promises: where auto takes the bound, POMCPe's
// defaults search as POMCP's do, step after step.
TEST(Planner, UnderTheBoundPomcpeDefaultsSearchAsPomcp) {
  for (auto model : {Hallway(), std::shared_ptr<const Model>(std::make_shared<Tiger>())}) {
    PlannerOptions pomcp;
    pomcp.algorithm = Algorithm::kPomcp;
    pomcp.seed = 5;
    PlannerOptions pomcpe = pomcp;
    pomcpe.algorithm = Algorithm::kPomcpe;
    auto p = MakePlanner(model, pomcp), q = MakePlanner(model, pomcpe);
    ASSERT_EQ(q->options().leaf_value, LeafValue::kBeliefBound) << model->name();
    ExpectSameSearches(model, std::move(p), std::move(q), /*steps=*/4, /*simulations=*/1500,
                       /*world_seed=*/11);
  }
}

TEST(Planner, SameSeedSameResultsBitForBit) {
  PlannerOptions o;
  o.seed = 99;
  auto p = MakePlanner(Hallway(), o), q = MakePlanner(Hallway(), o);
  for (int i = 0; i < 3; ++i) {
    auto a = p->Plan(Sims(3000)), b = q->Plan(Sims(3000));
    ExpectSameStats(*a, *b);
    for (size_t k = 0; k < a->actions.size(); ++k) {
      EXPECT_EQ(a->actions[k].dh, b->actions[k].dh);
      EXPECT_EQ(a->actions[k].max_dh, b->actions[k].max_dh);
    }
  }
  // The seed matters (with rollouts: under the belief bound, the default
  // here, the deterministic hallway's search hardly depends on it).
  o.seed = 100;
  o.leaf_value = LeafValue::kRollout;
  auto other = MakePlanner(Hallway(), o);
  auto c = other->Plan(Sims(3000));
  PlannerOptions first_seed;
  first_seed.leaf_value = LeafValue::kRollout;
  auto d = MakePlanner(Hallway(), first_seed)->Plan(Sims(3000));
  EXPECT_NE(c->model_steps, d->model_steps);
}

TEST(Planner, MaintainedReductionEqualsTheDefinition) {
  PlannerOptions o;
  o.entropy_gate = 0;  // DH itself, not the gated value
  auto p = MakePlanner(Hallway(1, /*at_e=*/true), o);
  auto plan = p->Plan(Sims(5000));
  ASSERT_TRUE(plan.ok());
  bool some_reduction = false;
  for (const ActionStats& a : plan->actions) {
    EXPECT_NEAR(a.dh, p->TEST_RootReductionByDefinition(a.action), 1e-9);
    some_reduction |= a.dh > 0.5;
  }
  // From E, moving backward into F reveals the hallway: log 2 of entropy.
  EXPECT_TRUE(some_reduction);
  EXPECT_NEAR(plan->actions[LH::kBackward].dh, std::log(2.0), 0.05);
}

TEST(Planner, ReductionStaysExactWhenTheNodeLimitLeavesParticlesUnplaced) {
  // A full tree drops the particles of new observations: n_a must count
  // only the particles the children hold, not the visits.
  PlannerOptions o;
  o.entropy_gate = 0;
  o.max_nodes = 12;
  auto p = MakePlanner(std::make_shared<Tiger>(), o);
  auto plan = p->Plan(Sims(5000));
  ASSERT_TRUE(plan.ok());
  ASSERT_TRUE(plan->tree_full);
  bool some_unplaced = false;
  for (const ActionStats& a : plan->actions) {
    int64_t held = 0;
    for (const RootChild& c : p->TEST_RootChildren(a.action)) held += c.particles->total();
    some_unplaced |= held < a.visits;
    EXPECT_NEAR(a.dh, p->TEST_RootReductionByDefinition(a.action), 1e-9) << "action " << a.action;
  }
  EXPECT_TRUE(some_unplaced);  // or the test shows nothing
}

TEST(Planner, ReductionStaysExactWithTheBoundsPriorVisits) {
  // Under leaf_value=belief_bound each action of a node starts with one
  // visit that placed no particle; n_a must not count it, at the root
  // (expanded before its first visit) as anywhere else.
  for (const int max_nodes : {0, 12}) {
    SCOPED_TRACE(max_nodes);
    PlannerOptions o;
    o.entropy_gate = 0;
    o.max_nodes = max_nodes;
    o.leaf_value = LeafValue::kBeliefBound;
    auto p = MakePlanner(std::make_shared<Tiger>(), o);
    auto plan = p->Plan(Sims(3000));
    ASSERT_TRUE(plan.ok());
    for (const ActionStats& a : plan->actions) {
      EXPECT_NEAR(a.dh, p->TEST_RootReductionByDefinition(a.action), 1e-9) << "action " << a.action;
    }
  }
}

TEST(Planner, UnderTheBoundTheRootStartsFromItsLookaheads) {
  // One simulation: every action of the root holds the bound's prior visit,
  // and the one simulated holds its return as well.
  PlannerOptions o;
  o.algorithm = Algorithm::kPomcp;
  o.leaf_value = LeafValue::kBeliefBound;
  auto p = MakePlanner(std::make_shared<Tiger>(), o);
  auto plan = p->Plan(Sims(1));
  ASSERT_TRUE(plan.ok());
  int64_t visits = 0;
  for (const ActionStats& a : plan->actions) {
    EXPECT_GE(a.visits, 1) << "action " << a.action;
    visits += a.visits;
  }
  EXPECT_EQ(visits, static_cast<int64_t>(plan->actions.size()) + 1);
}

TEST(Planner, AdvanceMakesTheChildTheRootWithItsCountsIntact) {
  auto p = MakePlanner(Hallway(), PlannerOptions{});
  ASSERT_TRUE(p->Plan(Sims(5000)).ok());
  auto children = p->TEST_RootChildren(LH::kForward);
  ASSERT_EQ(children.size(), 1u);  // deterministic: one observation
  const int64_t child_visits = children[0].visits;
  const int64_t child_particles = children[0].particles->total();
  const int observation = children[0].observation;
  ASSERT_GT(child_visits, 0);
  ASSERT_TRUE(p->Advance(LH::kForward, observation).ok());
  EXPECT_EQ(p->root_visits(), child_visits);
  EXPECT_EQ(p->TEST_root_particles().total(), std::max<int64_t>(child_particles, 1000));
  // Both hallways remain possible after one step north: entropy log 2.
  EXPECT_NEAR(p->Belief().entropy, std::log(2.0), 0.01);
  // The subtree's statistics came along: every visit of the child but the
  // one that expanded it chose one of its actions, and under the bound
  // (which leaf_value auto takes here) each action holds one prior visit too.
  ASSERT_EQ(p->options().leaf_value, LeafValue::kBeliefBound);
  int64_t tried = 0;
  for (const ActionStats& a : p->Statistics().actions) tried += a.visits;
  EXPECT_EQ(tried, child_visits - 1 + p->model().num_actions());
}

TEST(Planner, AdvanceKeepsEveryBranchOfTheReusedSubtree) {
  // Tiger's listen has two observations, so every kept action node has two
  // children to carry over. Each visit of an action node put one particle in
  // one of its children, so after the step the children still hold exactly
  // the action's visits between them. (SetRoot once kept only the first
  // child of each action and orphaned the others: 732 of 955.) Under the
  // belief bound an action's first visit is the bound's prior, which placed
  // no particle.
  for (const auto& [algorithm, leaf] :
       {std::pair{Algorithm::kPomcp, LeafValue::kRollout},
        std::pair{Algorithm::kPomcpe, LeafValue::kRollout},
        std::pair{Algorithm::kPomcp, LeafValue::kBeliefBound},
        std::pair{Algorithm::kPomcpe, LeafValue::kBeliefBound}}) {
    SCOPED_TRACE(LeafValueName(leaf));
    PlannerOptions o;
    o.algorithm = algorithm;
    o.leaf_value = leaf;
    auto p = MakePlanner(std::make_shared<Tiger>(), o);
    for (int step = 0; step < 3; ++step) {
      ASSERT_TRUE(p->Plan(Sims(3000)).ok());
      ASSERT_TRUE(p->Advance(Tiger::kListen, step % 2 == 0 ? Tiger::kTigerLeft
                                                           : Tiger::kTigerRight).ok());
      const PlanResult kept = p->Statistics();
      for (const ActionStats& a : kept.actions) {
        int64_t particles = 0;
        for (const RootChild& c : p->TEST_RootChildren(a.action)) {
          particles += c.particles->total();
        }
        const int64_t prior = leaf == LeafValue::kBeliefBound && a.visits > 0 ? 1 : 0;
        EXPECT_EQ(particles, a.visits - prior) << "step " << step << " action " << a.action;
      }
      if (kept.actions[Tiger::kListen].visits >= 40) {
        EXPECT_EQ(p->TEST_RootChildren(Tiger::kListen).size(), 2u) << "step " << step;
      }
    }
  }
}

TEST(Planner, ImpossibleObservationFailsAndLeavesThePlannerAsItWas) {
  PlannerOptions o;
  o.seed = 5;
  auto p = MakePlanner(Hallway(), o), twin = MakePlanner(Hallway(), o);
  ASSERT_TRUE(p->Plan(Sims(2000)).ok());
  ASSERT_TRUE(twin->Plan(Sims(2000)).ok());
  // Stepping forward from A can never show room F's "left" observation.
  const absl::Status bad = p->Advance(LH::kForward, 16);
  EXPECT_EQ(bad.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(bad.message(), HasSubstr("not possible"));
  EXPECT_EQ(p->Advance(-1, 0).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(p->Advance(0, 48).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(p->node_count(), twin->node_count());
  ExpectSameStats(*p->Plan(Sims(2000)), *twin->Plan(Sims(2000)));
  EXPECT_EQ(p->Belief().entropy, twin->Belief().entropy);
}

TEST(Planner, AdvanceToAnUnexpandedObservationTopsUpByRejection) {
  PlannerOptions o;
  o.particles = 500;
  auto p = MakePlanner(std::make_shared<Tiger>(), o);
  ASSERT_TRUE(p->Plan(Sims(10)).ok());
  ASSERT_TRUE(p->Advance(Tiger::kListen, Tiger::kTigerLeft).ok());
  EXPECT_GE(p->TEST_root_particles().total(), 500);
  // Bayes: P(tiger left | heard left) = 0.85.
  const BeliefSummary belief = p->Belief();
  ASSERT_FALSE(belief.top.empty());
  EXPECT_EQ(belief.top[0].name, "tiger_left");
  EXPECT_NEAR(belief.top[0].probability, 0.85, 0.05);
}

TEST(Planner, TerminalRootEndsTheEpisode) {
  auto model = Hallway(1, /*at_e=*/true);
  PlannerOptions o;
  auto p = MakePlanner(model, o);
  // Walk the optimal route by hand, feeding the planner the true observations.
  const LongHallway& lh = static_cast<const LongHallway&>(*model);
  State s = lh.MakeState(LH::kLeftHallway, 1, 2, LH::kWest);
  Rng rng(1);
  for (int a : {LH::kBackward, LH::kForward, LH::kForward, LH::kTurnRight, LH::kForward,
                LH::kForward, LH::kTurnLeft, LH::kForward, LH::kForward}) {
    ASSERT_FALSE(p->terminal());
    const StepResult r = lh.Step(s, a, rng);
    ASSERT_TRUE(p->Advance(a, r.observation).ok()) << lh.StateToString(s);
    s = r.next;
  }
  EXPECT_TRUE(lh.IsTerminal(s));
  EXPECT_TRUE(p->terminal());
  EXPECT_EQ(p->Plan(Sims(10)).status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(p->Advance(0, 0).code(), absl::StatusCode::kFailedPrecondition);
}

TEST(Planner, BudgetWithoutLimitsOrNegativeIsRejected) {
  auto p = MakePlanner(Hallway(), PlannerOptions{});
  EXPECT_EQ(p->Plan(Budget{}).status().code(), absl::StatusCode::kInvalidArgument);
  Budget negative;
  negative.simulations = -1;
  EXPECT_EQ(p->Plan(negative).status().code(), absl::StatusCode::kInvalidArgument);
  Budget time;
  time.time = absl::Milliseconds(-5);
  EXPECT_EQ(p->Plan(time).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(Planner, TimeBudgetAndDeadlineEndTheSearchAnytime) {
  auto p = MakePlanner(Hallway(2), PlannerOptions{});
  Budget b;
  b.time = absl::Milliseconds(30);
  auto timed = p->Plan(b);
  ASSERT_TRUE(timed.ok());
  EXPECT_GT(timed->simulations, 10);
  EXPECT_TRUE(RecommendsATriedAction(*timed));
  EXPECT_LT(timed->elapsed, absl::Seconds(2));  // loose: timing is measured in bench/
  Budget late;
  late.time = absl::Seconds(10);
  late.deadline = absl::Now() - absl::Seconds(1);  // already passed
  auto rushed = p->Plan(late);
  ASSERT_TRUE(rushed.ok());
  EXPECT_EQ(rushed->simulations, 1);  // one simulation always runs
  EXPECT_TRUE(rushed->stopped_early);
  EXPECT_TRUE(RecommendsATriedAction(*rushed));
}

TEST(Planner, CancelFlagStopsALongSearch) {
  auto p = MakePlanner(Hallway(2), PlannerOptions{});
  std::atomic<bool> cancel{false};
  Budget b;
  b.time = absl::Seconds(60);
  b.cancel = &cancel;
  std::thread stopper([&] {
    absl::SleepFor(absl::Milliseconds(20));
    cancel = true;
  });
  const absl::Time start = absl::Now();
  auto r = p->Plan(b);
  stopper.join();
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->stopped_early);
  EXPECT_LT(absl::Now() - start, absl::Seconds(10));
}

TEST(Planner, ShouldStopHookEndsTheSearch) {
  auto p = MakePlanner(Hallway(2), PlannerOptions{});
  Budget b;
  b.simulations = 100'000'000;
  int calls = 0;
  b.should_stop = [&] { return ++calls >= 3; };
  auto r = p->Plan(b);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->stopped_early);
  EXPECT_EQ(calls, 3);
  EXPECT_LT(r->elapsed, absl::Seconds(5));
}

// Tiger never ends, so every simulation takes exactly as many model steps
// as the horizon allows, tree and rollout together: gamma^d >= epsilon for
// d = 0 .. 6 at gamma = 0.5 and epsilon = 0.01, and max_depth when
// gamma = 1 (beyond the depths whose rollout lengths are tabled).
TEST(Planner, EverySimulationRunsExactlyToTheHorizon) {
  struct Horizon {
    double gamma;
    int max_depth;
    int64_t steps;
  };
  for (const Horizon h : {Horizon{0.5, 100, 7}, Horizon{1.0, 37, 37}, Horizon{1.0, 5000, 5000},
                          Horizon{0.95, 3, 3}}) {
    PlannerOptions o;
    o.gamma = h.gamma;
    o.max_depth = h.max_depth;
    o.epsilon = 0.01;
    o.leaf_value = LeafValue::kRollout;  // not Tiger's belief bound, which ends a simulation
    auto p = MakePlanner(std::make_shared<Tiger>(), o);
    auto r = p->Plan(Sims(40));
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->model_steps, 40 * h.steps) << "gamma " << h.gamma << " max_depth " << h.max_depth;
  }
}

TEST(Planner, NodeLimitStopsTheTreeGrowingButPlanStillAnswers) {
  PlannerOptions o;
  o.max_nodes = 200;
  auto p = MakePlanner(Hallway(2), o);
  auto r = p->Plan(Sims(20000));
  ASSERT_TRUE(r.ok());
  EXPECT_LE(r->nodes, 200);
  EXPECT_TRUE(r->tree_full);
  EXPECT_EQ(r->simulations, 20000);
  EXPECT_TRUE(RecommendsATriedAction(*r));
}

// From E facing west, moving backward enters F and reveals the hallway.
int FLeftObservation(const LongHallway& lh) {
  return lh.ObservationOf(lh.MakeState(LH::kLeftHallway, 2, 2, LH::kWest));
}

TEST(Planner, ShapingPaysForResolvingUncertaintyAndNothingOnceCertain) {
  auto model = Hallway(1, /*at_e=*/true);
  const auto& lh = static_cast<const LongHallway&>(*model);
  PlannerOptions plain;
  plain.seed = 3;
  PlannerOptions shaped = plain;
  shaped.shaping = 100;
  auto p = MakePlanner(model, plain), q = MakePlanner(model, shaped);
  auto a = p->Plan(Sims(4000)), b = q->Plan(Sims(4000));
  ASSERT_TRUE(a.ok() && b.ok());
  // Entering F turns log 2 of entropy into 0: the first step earns
  // 100 (log 2 - 0.95 * 0) more, later steps nothing.
  const double gain = b->actions[LH::kBackward].q - a->actions[LH::kBackward].q;
  EXPECT_NEAR(gain, 100 * std::log(2.0), 15);
  // Once the hallway is known every entropy is 0 and shaping is silent: the
  // two planners, advanced alike, must then search identically.
  auto p2 = MakePlanner(model, plain), q2 = MakePlanner(model, shaped);
  ASSERT_TRUE(p2->Advance(LH::kBackward, FLeftObservation(lh)).ok());
  ASSERT_TRUE(q2->Advance(LH::kBackward, FLeftObservation(lh)).ok());
  EXPECT_EQ(p2->Belief().entropy, 0.0);
  ExpectSameStats(*p2->Plan(Sims(3000)), *q2->Plan(Sims(3000)));
}

TEST(Planner, PomcpIgnoresEveryEntropyOption) {
  PlannerOptions base;
  base.algorithm = Algorithm::kPomcp;
  base.seed = 4;
  PlannerOptions noisy = base;
  noisy.e = 500;
  noisy.shaping = 50;
  noisy.entropy_gate = 3;
  noisy.entropy_discount = 0.5;
  noisy.entropy_decay = EntropyDecay::kUcb;
  auto p = MakePlanner(Hallway(), base), q = MakePlanner(Hallway(), noisy);
  ExpectSameStats(*p->Plan(Sims(3000)), *q->Plan(Sims(3000)));
}

TEST(Planner, InvalidOptionsNameTheField) {
  PlannerOptions o;
  o.c = -1;
  EXPECT_THAT(Planner::Create(Hallway(), o).status().message(), HasSubstr("option c"));
  o = PlannerOptions{};
  o.entropy_discount = 0;
  EXPECT_THAT(Planner::Create(Hallway(), o).status().message(), HasSubstr("entropy_discount"));
  o = PlannerOptions{};
  o.particles = 0;
  EXPECT_THAT(Planner::Create(Hallway(), o).status().message(), HasSubstr("particles"));
  EXPECT_FALSE(Planner::Create(nullptr, PlannerOptions{}).ok());
}

TEST(Planner, DefaultsComeFromTheModelsRewardRange) {
  auto p = MakePlanner(std::make_shared<Tiger>(), PlannerOptions{});
  EXPECT_DOUBLE_EQ(p->options().c, 110);  // the reward range
  EXPECT_DOUBLE_EQ(p->options().gamma, 0.95);
  // Tiger is small and enumerable: leaf_value=auto takes the bound, and
  // with it argmax Q and no entropy bonus.
  EXPECT_EQ(p->options().leaf_value, LeafValue::kBeliefBound);
  EXPECT_EQ(p->options().recommendation, Recommendation::kQ);
  EXPECT_EQ(p->options().e, 0);
  PlannerOptions rollouts;
  rollouts.leaf_value = LeafValue::kRollout;
  auto r = MakePlanner(std::make_shared<Tiger>(), rollouts);
  EXPECT_EQ(r->options().recommendation, Recommendation::kVisits);
  EXPECT_DOUBLE_EQ(r->options().e, 27.5);  // reward range / 4
  // An e the caller chose is kept under the bound.
  PlannerOptions chosen;
  chosen.e = 3;
  EXPECT_EQ(MakePlanner(std::make_shared<Tiger>(), chosen)->options().e, 3);
  PlannerOptions pomcp;
  pomcp.algorithm = Algorithm::kPomcp;
  auto q = MakePlanner(std::make_shared<Tiger>(), pomcp);
  EXPECT_EQ(q->options().e, 0);
  EXPECT_DOUBLE_EQ(q->options().c, 110);
  EXPECT_EQ(q->options().recommendation, Recommendation::kQ);
}

TEST(Planner, ThesisVariantIsSpecSectionOne) {
  PlannerOptions o;
  ASSERT_TRUE(ApplyVariant("thesis", &o).ok());
  EXPECT_EQ(o.entropy_discount, 1.0);
  EXPECT_EQ(o.entropy_gate, 0.0);
  EXPECT_EQ(o.entropy_decay, EntropyDecay::kLog);
  EXPECT_EQ(o.recommendation, Recommendation::kQ);
  EXPECT_EQ(o.k_threshold, 10);
  EXPECT_EQ(o.shaping, 0.0);
  EXPECT_FALSE(o.entropy_cap);
  ASSERT_TRUE(ApplyVariant("default", &o).ok());
  EXPECT_EQ(o.k_threshold, PlannerOptions{}.k_threshold);
  EXPECT_EQ(o.entropy_gate, PlannerOptions{}.entropy_gate);
  EXPECT_TRUE(o.entropy_cap);
  EXPECT_EQ(ApplyVariant("best", &o).code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace pomcpe
