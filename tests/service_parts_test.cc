// Copyright 2026 The pomcpe Authors.
//
// The service's parts on their own, without a server: the messages'
// conversion (server/convert.h), the call's time (server/call_deadline.h),
// the search in turns (server/search_turns.h) and the operator's log
// (server/rpc_log.h).

#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "absl/time/clock.h"
#include "domains/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "port/status_reason.h"
#include "server/call_deadline.h"
#include "server/convert.h"
#include "server/cpu_slots.h"
#include "server/rpc_log.h"
#include "server/search_turns.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

std::shared_ptr<const Model> Tiger() {
  absl::StatusOr<std::unique_ptr<Model>> model = MakeModel("tiger", "");
  EXPECT_TRUE(model.ok()) << model.status();
  return std::shared_ptr<const Model>(*std::move(model));
}

std::unique_ptr<Planner> TigerPlanner() {
  PlannerOptions options;
  options.leaf_value = LeafValue::kRollout;
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(Tiger(), options);
  EXPECT_TRUE(planner.ok()) << planner.status();
  return *std::move(planner);
}

TEST(Convert, ABudgetPastTheServersLimitsIsRefusedAsALimitAndAnEmptyOneAsInvalid) {
  const BudgetLimits limits{absl::Seconds(2), 1000};
  v1::PlanRequest request;
  request.mutable_time_budget()->set_seconds(3);
  absl::StatusOr<Budget> budget = BudgetOf(request, limits);
  ASSERT_EQ(budget.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(IsAtServerLimit(budget.status()));
  EXPECT_THAT(budget.status().message(), HasSubstr("--max_budget"));

  request.clear_time_budget();
  request.set_max_simulations(1001);
  EXPECT_TRUE(IsAtServerLimit(BudgetOf(request, limits).status()));

  request.set_max_simulations(0);
  budget = BudgetOf(request, limits);
  EXPECT_EQ(budget.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(IsAtServerLimit(budget.status()));

  request.set_max_simulations(10);
  request.mutable_time_budget()->set_nanos(5'000'000);
  budget = BudgetOf(request, limits);
  ASSERT_TRUE(budget.ok()) << budget.status();
  EXPECT_EQ(budget->simulations, 10);
  EXPECT_EQ(budget->time, absl::Milliseconds(5));
}

TEST(Convert, AnAdvanceNamesItsStepByNameOrIndexAndARefusalListsTheNames) {
  const std::shared_ptr<const Model> tiger = Tiger();
  v1::AdvanceRequest request;
  EXPECT_THAT(ActionOf(*tiger, request).status().message(), HasSubstr("action_index"));
  request.set_action_name("listen");
  absl::StatusOr<int> action = ActionOf(*tiger, request);
  ASSERT_TRUE(action.ok()) << action.status();
  EXPECT_EQ(tiger->ActionName(*action), "listen");
  request.set_action_name("jump");
  const absl::Status unknown = ActionOf(*tiger, request).status();
  EXPECT_THAT(unknown.message(), HasSubstr("'jump'"));
  EXPECT_THAT(unknown.message(), HasSubstr("listen"));
  request.set_observation_index(tiger->num_observations());
  EXPECT_THAT(ObservationOf(*tiger, request).status().message(), HasSubstr("out of range"));
  request.set_observation_index(0);
  EXPECT_EQ(ObservationOf(*tiger, request)->index, 0);
}

TEST(Convert, ATreeQueryHasItsDefaultsAndItsNodeLimit) {
  v1::GetTreeRequest request;
  absl::StatusOr<TreeQuery> query = TreeQueryOf(request);
  ASSERT_TRUE(query.ok());
  EXPECT_EQ(query->max_depth, 2);
  EXPECT_EQ(query->max_nodes, 200);
  request.set_max_nodes(10001);
  EXPECT_TRUE(IsAtServerLimit(TreeQueryOf(request).status()));
  request.set_max_nodes(10);
  request.set_max_depth(0);
  EXPECT_FALSE(TreeQueryOf(request).ok());
}

TEST(Convert, APlanResultBecomesItsResponseActionByAction) {
  const std::shared_ptr<const Model> tiger = Tiger();
  PlanResult result;
  result.best_action = 1;
  result.simulations = 7;
  result.elapsed = absl::Milliseconds(3);
  for (int a = 0; a < tiger->num_actions(); ++a) {
    result.actions.push_back(ActionStats{a, 10 + a, 0.5 * a, 0.1, 0.2});
  }
  v1::PlanResponse response;
  FillPlan(*tiger, result, &response);
  EXPECT_EQ(response.best_action(), 1);
  EXPECT_EQ(response.best_action_name(), tiger->ActionName(1));
  ASSERT_EQ(response.actions_size(), tiger->num_actions());
  EXPECT_EQ(response.actions(2).visits(), 12);
  EXPECT_EQ(response.actions(2).name(), tiger->ActionName(2));
  EXPECT_EQ(response.elapsed().nanos(), 3'000'000);
  EXPECT_EQ(response.simulations(), 7);
}

TEST(CallDeadline, ACallWithoutADeadlineHasNoEndAndAShortOneKeepsFourFifths) {
  EXPECT_EQ(CallEnd(std::chrono::system_clock::time_point::max()), absl::InfiniteFuture());
  EXPECT_EQ(SearchDeadline(absl::InfiniteFuture(), absl::Now(), absl::Milliseconds(20)),
            absl::InfiniteFuture());
  const absl::Time now = absl::FromUnixSeconds(1000);
  // Far off: the margin.
  EXPECT_EQ(SearchDeadline(now + absl::Seconds(1), now, absl::Milliseconds(20)),
            now + absl::Seconds(1) - absl::Milliseconds(20));
  // 50 ms left: a fifth of it, 10 ms, is less than the margin.
  EXPECT_EQ(SearchDeadline(now + absl::Milliseconds(50), now, absl::Milliseconds(20)),
            now + absl::Milliseconds(40));
  // Already passed: no margin at all.
  EXPECT_EQ(SearchDeadline(now - absl::Seconds(1), now, absl::Milliseconds(20)),
            now - absl::Seconds(1));
}

TEST(CallDeadline, ASearchWithLessThanHalfItsTimeOnACoreWasStarved) {
  Budget timed;
  timed.time = absl::Milliseconds(100);
  EXPECT_TRUE(Starved(timed, 10, absl::Milliseconds(49)));
  EXPECT_FALSE(Starved(timed, 10, absl::Milliseconds(50)));
  EXPECT_FALSE(Starved(Budget(), 10, absl::ZeroDuration()));
}

TEST(CallDeadline, ASearchThatRanAllItsSimulationsWasNotStarvedWhateverItsTime) {
  Budget both;
  both.time = absl::Milliseconds(200);
  both.simulations = 5000;
  EXPECT_FALSE(Starved(both, 5000, absl::Milliseconds(10)));
  EXPECT_TRUE(Starved(both, 4999, absl::Milliseconds(10)));
}

TEST(SearchTurns, ATurnAddsItsCountsAndLeavesTheTreesStatistics) {
  PlanResult search;
  search.simulations = 10;
  search.model_steps = 100;
  search.max_depth = 5;
  PlanResult turn;
  turn.best_action = 2;
  turn.simulations = 3;
  turn.model_steps = 30;
  turn.max_depth = 4;
  turn.tree_full = true;
  turn.nodes = 77;
  AddTurn(turn, &search);
  EXPECT_EQ(search.best_action, 2);
  EXPECT_EQ(search.simulations, 13);
  EXPECT_EQ(search.model_steps, 130);
  EXPECT_EQ(search.max_depth, 5);
  EXPECT_TRUE(search.tree_full);
  EXPECT_EQ(search.nodes, 77);
}

TEST(SearchTurns, ASearchThatOthersWaitForGoesInTurnsAndRunsItsWholeBudget) {
  std::unique_ptr<Planner> planner = TigerPlanner();
  // One core, a slice of 1 ms, and another caller that keeps asking for it:
  // the search hands the core over again and again.
  CpuSlots slots(1, absl::Milliseconds(1));
  CpuSlots::Hold core(&slots, absl::InfiniteFuture());
  ASSERT_TRUE(core.held());
  std::atomic<bool> done{false};
  std::atomic<int> other_turns{0};
  std::thread other([&] {
    while (!done.load()) {
      if (slots.Acquire(absl::Now() + absl::Seconds(5))) {
        ++other_turns;
        slots.Release();
      }
      absl::SleepFor(absl::Microseconds(100));
    }
  });
  Budget budget;
  budget.simulations = 200'000;
  absl::StatusOr<SearchTurnsResult> searched =
      SearchInTurns(*planner, budget, core, nullptr, nullptr);
  done = true;
  other.join();
  ASSERT_TRUE(searched.ok()) << searched.status();
  EXPECT_EQ(searched->plan.simulations, 200'000);
  EXPECT_GE(other_turns.load(), 2);
  EXPECT_EQ(searched->plan.nodes, planner->node_count());
  EXPECT_GT(searched->on_core, absl::ZeroDuration());
  EXPECT_GE(searched->plan.elapsed, searched->on_core);
}

TEST(SearchTurns, AnAbandonedSearchStopsWellBeforeItsBudget) {
  std::unique_ptr<Planner> planner = TigerPlanner();
  CpuSlots::Hold core(nullptr, absl::InfiniteFuture());
  Budget budget;
  budget.time = absl::Seconds(30);
  const absl::Time stop_at = absl::Now() + absl::Milliseconds(50);
  const absl::Time started = absl::Now();
  absl::StatusOr<SearchTurnsResult> searched =
      SearchInTurns(*planner, budget, core, nullptr, [&] { return absl::Now() >= stop_at; });
  ASSERT_TRUE(searched.ok()) << searched.status();
  EXPECT_LT(absl::Now() - started, absl::Seconds(5));
  EXPECT_GT(searched->plan.simulations, 0);
}

std::string LogOf(int verbosity, const absl::Status& status) {
  std::FILE* f = std::tmpfile();
  RpcLog log(verbosity, "Plan", "id\n", "sqlite:/secret/path.db", f);
  log.Done(status);
  std::rewind(f);
  std::string out;
  char buffer[512];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, f)) out.append(buffer, n);
  std::fclose(f);
  return out;
}

TEST(RpcLog, RefusalsAtALimitAreLoggedAtAnyVerbosityAndOtherCallsOnlyWhenAsked) {
  EXPECT_EQ(LogOf(0, absl::OkStatus()), "");
  EXPECT_EQ(LogOf(0, absl::InvalidArgumentError("limit --max_ in the text alone")), "");
  EXPECT_THAT(LogOf(0, AtServerLimit(absl::InvalidArgumentError("too big"))),
              HasSubstr("rpc method=Plan session='id\\n' code=3"));
  EXPECT_THAT(LogOf(0, absl::ResourceExhaustedError("full")), HasSubstr("code=8"));
  EXPECT_THAT(LogOf(1, absl::OkStatus()), HasSubstr("code=0 duration_ms="));
}

TEST(RpcLog, AStoreFailureIsLoggedWithTheStoresNameWhichTheStatusLacks) {
  const absl::Status failed =
      SessionStoreError(absl::StatusCode::kUnavailable, "the server's session store: locked");
  const std::string log = LogOf(0, failed);
  // The store named where the message names its role, and escaped as
  // every logged message is.
  EXPECT_THAT(log, HasSubstr("store error: the session store sqlite:/secret/path.db: locked"));
  EXPECT_EQ(LogOf(0, absl::UnavailableError("other")), "");
}

TEST(StatusReason, ARewrappedStatusKeepsItsReasons) {
  const absl::Status why = AtServerLimit(
      SessionStoreError(absl::StatusCode::kDataLoss, "the server's session store: corrupt"));
  const absl::Status wrapped = Rewrapped(absl::StatusCode::kDataLoss, "session x: ", why);
  EXPECT_EQ(wrapped.message(), "session x: the server's session store: corrupt");
  EXPECT_TRUE(IsAtServerLimit(wrapped));
  EXPECT_TRUE(IsSessionStoreError(wrapped));
}

}  // namespace
}  // namespace pomcpe
