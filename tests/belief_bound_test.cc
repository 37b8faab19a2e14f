// Copyright 2026 The pomcpe Authors.
//
// BeliefBound (planner/belief_bound.h) against facts derived by hand or by
// other solvers: Tiger's Bayes update, the corridors' closed-form values
// and exact optima (models/corridors/optima.tsv), SARSOP's bounds on the
// classic files (models/reference-values.tsv), which a lower bound must not
// exceed; and the search that reads it, on a corridor no rollout solves.

#include "planner/belief_bound.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "domains/registry.h"
#include "domains/tiger.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/belief_bound_cache.h"
#include "planner/planner.h"
#include "tests/corridor_optima.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

std::shared_ptr<const Model> File(const std::string& relative) {
  absl::StatusOr<std::unique_ptr<Model>> model =
      MakeModel("pomdp_file", "path=" + std::string(POMCPE_MODELS_DIR) + "/" + relative);
  EXPECT_TRUE(model.ok()) << relative << ": " << model.status();
  return model.ok() ? std::shared_ptr<const Model>(*std::move(model)) : nullptr;
}

std::shared_ptr<const BeliefBound> Bound(const Model& model) {
  absl::StatusOr<std::shared_ptr<const BeliefBound>> bound =
      BeliefBound::Build(model, model.discount(), BeliefBound::Limits());
  EXPECT_TRUE(bound.ok()) << bound.status();
  return bound.ok() ? *bound : nullptr;
}

// Tiger's bound with the even belief and the belief after hearing the
// tiger on the left once.
struct TigerBeliefs {
  std::shared_ptr<const BeliefBound> bound;
  BeliefBound::Scratch scratch;
  BeliefBound::Belief even, heard;
};

// False (with a failure recorded) if the bound or either belief is missing.
bool TigerAfterOneListen(const Tiger& tiger, TigerBeliefs* out) {
  out->bound = Bound(tiger);
  if (out->bound == nullptr) return false;
  const std::vector<State> samples = {Tiger::kTigerLeft, Tiger::kTigerRight};
  const bool ok = out->bound->FromSamples(samples, out->scratch, &out->even) &&
                  out->bound->Update(out->even, Tiger::kListen, /*hear left=*/0, out->scratch,
                                     &out->heard);
  EXPECT_TRUE(ok);
  return ok;
}

TEST(BeliefBound, TigersUpdateAfterOneListenIsEightyFiveToFifteen) {
  const Tiger tiger;  // accuracy 0.85
  TigerBeliefs t;
  ASSERT_TRUE(TigerAfterOneListen(tiger, &t));
  const BeliefBound& bound = *t.bound;
  const BeliefBound::Belief& heard = t.heard;
  ASSERT_EQ(heard.states.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const double expected = heard.states[k] == 0 ? 0.85 : 0.15;  // state 0: tiger left
    EXPECT_NEAR(heard.probabilities[k], expected, 1e-12);
  }
  // A second consistent listen: 0.85^2 / (0.85^2 + 0.15^2).
  BeliefBound::Belief twice;
  ASSERT_TRUE(bound.Update(heard, Tiger::kListen, /*hear left=*/0, t.scratch, &twice));
  for (size_t k = 0; k < 2; ++k) {
    const double left = 0.7225 / (0.7225 + 0.0225);
    EXPECT_NEAR(twice.probabilities[k], twice.states[k] == 0 ? left : 1 - left, 1e-12);
  }
}

TEST(BeliefBound, TigersBoundAtTheStartIsSarsopsValueFromBelow) {
  // SARSOP brackets the optimum of this problem (tiger.95) in
  // [19.3711, 19.3721]; Perseus over the listening beliefs reaches it.
  const Tiger tiger;
  const std::shared_ptr<const BeliefBound> bound = Bound(tiger);
  ASSERT_NE(bound, nullptr);
  EXPECT_LE(bound->initial_value(), 19.3721);
  EXPECT_GE(bound->initial_value(), 19.0);
  // A certain belief is worth opening the other door now and every reset
  // after: at least 10 + 0.95 * 19.3711 - (rounding) and at most 10 + 0.95 * 19.3721.
  BeliefBound::Scratch scratch;
  BeliefBound::Belief left;
  const std::vector<State> sure = {Tiger::kTigerLeft};
  ASSERT_TRUE(bound->FromSamples(sure, scratch, &left));
  EXPECT_LE(bound->Value(left), 10 + 0.95 * 19.3721);
  EXPECT_GE(bound->Value(left), 10 + 0.95 * 19.0);
}

TEST(BeliefBound, TigersLookaheadIsTheStepsRewardPlusTheDiscountedBoundAfterIt) {
  // From the even belief: opening a door pays -100 or +10 at even odds and
  // restarts the problem (the even belief again); listening costs 1 and
  // hears either side with probability 1/2, each worth the same by symmetry.
  const Tiger tiger;
  TigerBeliefs t;
  ASSERT_TRUE(TigerAfterOneListen(tiger, &t));
  const BeliefBound* bound = t.bound.get();
  const BeliefBound::Belief& even = t.even;
  const BeliefBound::Belief& heard = t.heard;
  BeliefBound::Scratch& scratch = t.scratch;
  const double v_even = bound->Value(even);
  EXPECT_NEAR(bound->Lookahead(even, Tiger::kOpenLeft, scratch), -45 + 0.95 * v_even, 1e-9);
  EXPECT_NEAR(bound->Lookahead(even, Tiger::kOpenRight, scratch), -45 + 0.95 * v_even, 1e-9);
  EXPECT_NEAR(bound->Lookahead(even, Tiger::kListen, scratch),
              -1 + 0.95 * bound->Value(heard), 1e-9);
  // Where the backups have converged, the bound is its own best lookahead.
  EXPECT_NEAR(bound->Lookahead(even, Tiger::kListen, scratch), v_even, 1e-6);
}

using testing_corridors::Corridor;

TEST(BeliefBound, OnEveryCorridorItIsTheExactOptimumFromBelow) {
  // optima.tsv holds each corridor's exact optimum over 80 steps; the
  // optimal plan ends within 2 L + 1 steps, so it is the discounted optimum.
  const std::vector<Corridor> family = testing_corridors::ReadOptima();
  ASSERT_EQ(family.size(), 8u);
  for (const Corridor& c : family) {
    SCOPED_TRACE(c.file);
    const std::shared_ptr<const Model> model = File("corridors/" + c.file);
    ASSERT_NE(model, nullptr);
    const std::shared_ptr<const BeliefBound> bound = Bound(*model);
    ASSERT_NE(bound, nullptr);
    EXPECT_LE(bound->initial_value(), c.optimum + 1e-6);  // optima.tsv: 6 decimals
    EXPECT_GE(bound->initial_value(), c.optimum - 1e-6);
  }
}

TEST(BeliefBound, InACorridorAKnownPrizeIsWorthTheWalkBackAndTheDoor) {
  // Prize known to be behind a, agent in cell x of L: walk d = L - 1 - x
  // cells east (-1 each) and open a (+100):
  //   V = -(1 - 0.95^d) / 0.05 + 0.95^d * 100.
  const std::shared_ptr<const Model> model = File("corridors/corridor-L6-p1.pomdp");
  ASSERT_NE(model, nullptr);
  const std::shared_ptr<const BeliefBound> bound = Bound(*model);
  ASSERT_NE(bound, nullptr);
  BeliefBound::Scratch scratch;
  for (int x = 0; x < 6; ++x) {
    SCOPED_TRACE(x);
    BeliefBound::Belief known;
    const std::vector<State> at = {static_cast<State>(x)};  // c<x>a
    ASSERT_TRUE(bound->FromSamples(at, scratch, &known));
    const int d = 5 - x;
    const double expected = -(1 - std::pow(0.95, d)) / 0.05 + std::pow(0.95, d) * 100;
    EXPECT_NEAR(bound->Value(known), expected, 1e-6);
  }
}

TEST(BeliefBound, OnTheClassicFilesItStaysBelowSarsopsUpperBoundAndMeetsItsLowerWhereItConverged) {
  // A lower bound above an upper bound on the optimum would be a bug; where
  // SARSOP converged, its lower bound is the optimum to 4 digits, and the
  // bound reaches it. (A tenth of the default work: enough for those.)
  std::ifstream in(std::string(POMCPE_MODELS_DIR) + "/reference-values.tsv");
  std::string line;
  int checked = 0, converged = 0;
  BeliefBound::Limits limits;
  limits.max_work /= 10;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string file, start, lower, upper, cpu, status;
    int states, actions, observations;
    double discount;
    fields >> file >> states >> actions >> observations >> discount >> start >> lower >> upper >>
        cpu >> status;
    if (upper == "-" || discount >= 1) continue;
    SCOPED_TRACE(file);
    const std::shared_ptr<const Model> model = File(file);
    ASSERT_NE(model, nullptr);
    absl::StatusOr<std::shared_ptr<const BeliefBound>> bound =
        BeliefBound::Build(*model, model->discount(), limits);
    ASSERT_TRUE(bound.ok()) << bound.status();
    const double value = (*bound)->initial_value();
    const double hi = std::stod(upper), lo = std::stod(lower);
    EXPECT_LE(value, hi + 1e-6 * std::fabs(hi));
    if (status == "converged") {
      EXPECT_GE(value, lo - 1e-5 * std::fabs(lo));
      ++converged;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 15);
  EXPECT_EQ(converged, 9);
}

TEST(BeliefBound, IsRefusedWhereItCannotBeBuilt) {
  const Tiger tiger;
  absl::StatusOr<std::shared_ptr<const BeliefBound>> undiscounted =
      BeliefBound::Build(tiger, 1.0, BeliefBound::Limits());
  EXPECT_EQ(undiscounted.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(undiscounted.status().message(), HasSubstr("discount in (0, 1), got 1"));
  BeliefBound::Limits small;
  small.max_states = 1;
  absl::StatusOr<std::shared_ptr<const BeliefBound>> too_big =
      BeliefBound::Build(tiger, 0.95, small);
  EXPECT_EQ(too_big.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(too_big.status().message(), HasSubstr("at most 1 states; tiger has 2"));

  // A deadline ends the build: the second question (after 10^7
  // multiply-adds of hallway's backups) says stop.
  const std::shared_ptr<const Model> hallway = File("hallway.pomdp");
  ASSERT_NE(hallway, nullptr);
  int asked = 0;
  absl::StatusOr<std::shared_ptr<const BeliefBound>> stopped = BeliefBound::Build(
      *hallway, 0.95, BeliefBound::Limits(), [&asked]() -> absl::Status {
        return ++asked < 2 ? absl::OkStatus() : absl::DeadlineExceededError("load time is up");
      });
  EXPECT_EQ(stopped.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(asked, 2);

  PlannerOptions options;
  options.leaf_value = LeafValue::kBeliefBound;
  absl::StatusOr<std::unique_ptr<Model>> big = MakeModel("rocksample", "n=11,k=11");
  ASSERT_TRUE(big.ok()) << big.status();
  absl::StatusOr<std::unique_ptr<Planner>> planner =
      Planner::Create(std::shared_ptr<const Model>(*std::move(big)), options);
  EXPECT_EQ(planner.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(planner.status().message(),
              HasSubstr("planner option leaf_value belief_bound: the belief bound needs at most"));
}

// One episode of the corridor against its own model, the planner's
// recommendation played; the discounted return.
double PlayCorridor(const std::shared_ptr<const Model>& model, const PlannerOptions& options,
                    uint64_t seed) {
  PlannerOptions o = options;
  o.seed = seed;
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, o);
  EXPECT_TRUE(planner.ok()) << planner.status();
  if (!planner.ok()) return 0;
  Rng world(seed * 7919 + 1);
  State s = model->SampleInitialState(world);
  double total = 0, discount = 1;
  Budget budget;
  budget.simulations = 2000;
  for (int step = 0; step < 80; ++step) {
    absl::StatusOr<PlanResult> plan = (*planner)->Plan(budget);
    EXPECT_TRUE(plan.ok()) << plan.status();
    if (!plan.ok()) return total;
    const StepResult r = model->Step(s, plan->best_action, world);
    total += discount * r.reward;
    discount *= model->discount();
    if (model->StateToString(r.next) == "done") break;
    if (!(*planner)->Advance(plan->best_action, r.observation).ok()) break;
    s = r.next;
  }
  return total;
}

TEST(BeliefBound, IsBuiltOncePerModelAndDiscountWhileTheModelLives) {
  const std::shared_ptr<const Model> tiger = std::make_shared<Tiger>();
  absl::StatusOr<std::shared_ptr<const BeliefBound>> first = SharedBeliefBound(tiger, 0.95);
  absl::StatusOr<std::shared_ptr<const BeliefBound>> again = SharedBeliefBound(tiger, 0.95);
  ASSERT_TRUE(first.ok() && again.ok());
  EXPECT_EQ(first->get(), again->get());
  // Another discount is another bound, worth less at the start.
  absl::StatusOr<std::shared_ptr<const BeliefBound>> shorter = SharedBeliefBound(tiger, 0.75);
  ASSERT_TRUE(shorter.ok());
  EXPECT_NE(shorter->get(), first->get());
  EXPECT_LT((*shorter)->initial_value(), (*first)->initial_value());
  // An equal model is another model: its own bound, equal in value.
  const std::shared_ptr<const Model> twin = std::make_shared<Tiger>();
  absl::StatusOr<std::shared_ptr<const BeliefBound>> twins = SharedBeliefBound(twin, 0.95);
  ASSERT_TRUE(twins.ok());
  EXPECT_NE(twins->get(), first->get());
  EXPECT_DOUBLE_EQ((*twins)->initial_value(), (*first)->initial_value());
  // Planners of the model share it: the bound outlives none of them.
  PlannerOptions options;
  options.leaf_value = LeafValue::kBeliefBound;
  ASSERT_TRUE(Planner::Create(tiger, options).ok());
  EXPECT_EQ(SharedBeliefBound(tiger, 0.95)->get(), first->get());
}

TEST(BeliefBound, AnInterruptedBuildIsNotRememberedAsTheModelsBound) {
  // 4x3.95's build does about 1.7e8 multiply-adds: it is asked 17 times.
  const std::shared_ptr<const Model> model = File("4x3.95.pomdp");
  ASSERT_NE(model, nullptr);
  auto stop = [] { return absl::DeadlineExceededError("out of time"); };
  absl::StatusOr<std::shared_ptr<const BeliefBound>> cut =
      SharedBeliefBound(model, model->discount(), stop);
  EXPECT_EQ(cut.status().code(), absl::StatusCode::kDeadlineExceeded);
  absl::StatusOr<std::shared_ptr<const BeliefBound>> whole =
      SharedBeliefBound(model, model->discount());
  ASSERT_TRUE(whole.ok()) << whole.status();
  EXPECT_NEAR((*whole)->initial_value(), 1.88988, 1e-3);  // SARSOP: 1.88988 / 1.89085
}

TEST(BeliefBound, LeafValueAutoTakesTheBoundWhereItSaysSomethingAndRolloutsElsewhere) {
  auto chosen = [](const std::shared_ptr<const Model>& model, absl::string_view variant) {
    PlannerOptions options;  // POMCPe
    options.leaf_value = LeafValue::kAuto;
    if (variant == "thesis") {
      EXPECT_TRUE(ApplyVariant(variant, &options).ok());
    }
    absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, options);
    EXPECT_TRUE(planner.ok()) << planner.status();
    return planner.ok() ? std::make_pair((*planner)->options().leaf_value,
                                         (*planner)->options().recommendation)
                        : std::make_pair(LeafValue::kAuto, Recommendation::kAuto);
  };
  const std::shared_ptr<const Model> tiger = std::make_shared<Tiger>();
  EXPECT_EQ(chosen(tiger, "default"), std::make_pair(LeafValue::kBeliefBound, Recommendation::kQ));
  // The thesis's form keeps its rollouts.
  EXPECT_EQ(chosen(tiger, "thesis").first, LeafValue::kRollout);
  // Discount 1: no bound.
  const std::shared_ptr<const Model> concert = File("concert.pomdp");
  ASSERT_NE(concert, nullptr);
  EXPECT_EQ(chosen(concert, "default"),
            std::make_pair(LeafValue::kRollout, Recommendation::kVisits));
  // 870 states, under kAutomaticBoundMaxStates: the bound.
  const std::shared_ptr<const Model> tagavoid = File("tagavoid.pomdp");
  ASSERT_NE(tagavoid, nullptr);
  EXPECT_EQ(chosen(tagavoid, "default").first, LeafValue::kBeliefBound);
  // 12 544 states: over kAutomaticBoundMaxStates, refused before any build.
  absl::StatusOr<std::unique_ptr<Model>> rocksample = MakeModel("rocksample", "n=7,k=8");
  ASSERT_TRUE(rocksample.ok());
  EXPECT_EQ(chosen(std::shared_ptr<const Model>(*std::move(rocksample)), "default").first,
            LeafValue::kRollout);
  // A model whose best plan is blind (one state; "stay" pays 1, "leave"
  // pays 0): the backups raise nothing at the start, so the leaves would
  // carry nothing a rollout does not.
  const std::string path = ::testing::TempDir() + "/blind.pomdp";
  {
    std::ofstream out(path);
    out << "discount: 0.9\nvalues: reward\nstates: 1\nactions: stay leave\n"
           "observations: o\nT: * identity\nO: * uniform\nR: stay : * : * : * 1\n";
  }
  absl::StatusOr<std::unique_ptr<Model>> blind = MakeModel("pomdp_file", "path=" + path);
  ASSERT_TRUE(blind.ok()) << blind.status();
  const std::shared_ptr<const Model> blind_model(*std::move(blind));
  absl::StatusOr<std::shared_ptr<const BeliefBound>> bound =
      SharedBeliefBound(blind_model, blind_model->discount());
  ASSERT_TRUE(bound.ok());
  EXPECT_NEAR((*bound)->initial_value(), 10.0, 1e-6);  // 1 / (1 - 0.9)
  EXPECT_NEAR((*bound)->initial_value(), (*bound)->blind_initial_value(), 1e-9);
  EXPECT_EQ(chosen(blind_model, "default").first, LeafValue::kRollout);
}

TEST(BeliefBound, LeafValueAutoReturnsAnInterruptionAsTheCallersDeadline) {
  const std::shared_ptr<const Model> model = File("milos-aaai97.pomdp");
  ASSERT_NE(model, nullptr);
  PlannerOptions options;
  options.leaf_value = LeafValue::kAuto;
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(
      model, options, [] { return absl::DeadlineExceededError("out of time"); });
  EXPECT_EQ(planner.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(std::string(planner.status().message()), HasSubstr("leaf_value auto"));
}

TEST(BeliefBound, WithItTheSearchWalksToTheSensorAndBackWhereRolloutsDoNot) {
  // corridor-L10-p1: the sensor nine cells from the doors; optimum 25.28.
  // The file's default MDP rollout never opens a door (-19.67 over 80
  // steps), random rollouts open one blind (0 on average).
  const std::shared_ptr<const Model> model = File("corridors/corridor-L10-p1.pomdp");
  ASSERT_NE(model, nullptr);
  for (Algorithm algorithm : {Algorithm::kPomcp, Algorithm::kPomcpe}) {
    SCOPED_TRACE(algorithm == Algorithm::kPomcp ? "pomcp" : "pomcpe");
    PlannerOptions bounded, rolled;
    bounded.algorithm = rolled.algorithm = algorithm;
    bounded.leaf_value = LeafValue::kBeliefBound;
    rolled.leaf_value = LeafValue::kRollout;
    double with_bound = 0, with_rollout = 0;
    const int episodes = 4;
    for (int i = 0; i < episodes; ++i) {
      with_bound += PlayCorridor(model, bounded, 11 + i) / episodes;
      with_rollout += PlayCorridor(model, rolled, 11 + i) / episodes;
    }
    EXPECT_GE(with_bound, 0.85 * 25.282432);
    EXPECT_LT(with_rollout, 0.5 * 25.282432);
  }
}

TEST(BeliefBound, BothParallelSearchesReadTheBoundAndSolveAShortCorridor) {
  // corridor-L6-p1 (optimum 48.26): each tree of root_trees, and each
  // thread of shared_tree, filters its own path.
  const std::shared_ptr<const Model> model = File("corridors/corridor-L6-p1.pomdp");
  ASSERT_NE(model, nullptr);
  for (ParallelSearch parallel : {ParallelSearch::kRootTrees, ParallelSearch::kSharedTree}) {
    SCOPED_TRACE(ParallelSearchName(parallel));
    PlannerOptions options;
    options.algorithm = Algorithm::kPomcp;
    options.leaf_value = LeafValue::kBeliefBound;
    options.search_threads = 2;
    options.parallel_search = parallel;
    EXPECT_GE(PlayCorridor(model, options, 5), 0.85 * 48.256011);
  }
}

}  // namespace
}  // namespace pomcpe
