// Copyright 2026 The pomcpe Authors.
//
// Hostile clients, crashes: the deepest search a client may ask for, from
// several sessions at once and with every search layout, then every call
// that walks or frees such a tree, ends no process and no other session.

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "google/protobuf/util/time_util.h"
#include "gtest/gtest.h"
#include "tests/hostile/hostile_server.h"

namespace pomcpe {
namespace hostile {
namespace {

using ::google::protobuf::util::TimeUtil;

// One state that never ends and never discounts away: every simulation
// goes one level deeper than the last, down to max_depth.
v1::CreateSessionRequest Chain(v1::Algorithm algorithm, int threads, const char* layout) {
  v1::CreateSessionRequest request = InlineModel(
      Preamble(1, 1, 1, 1.0) + "T: 0 identity\nO: 0 uniform\nR: 0 : 0 : 0 : 0 1\n");
  request.set_params("rollout=random");
  v1::PlannerConfig* planner = request.mutable_planner();
  planner->set_algorithm(algorithm);
  planner->set_max_depth(100000);
  planner->set_epsilon(1e-300);
  planner->set_particles(10);
  planner->set_search_threads(threads);
  planner->set_parallel_search(layout);
  return request;
}

// Plans `sessions` at once, each with `budget`; the deepest tree seen.
int PlanAll(HostileServer& server, const std::vector<v1::Session>& sessions,
            const v1::PlanRequest& budget) {
  std::atomic<int> deepest{0};
  std::vector<std::thread> threads;
  for (const v1::Session& s : sessions) {
    threads.emplace_back([&, id = s.session_id()] {
      v1::PlanRequest plan = budget;
      plan.set_session_id(id);
      v1::PlanResponse response;
      const grpc::Status status = server.stub().Plan(server.Context().get(), plan, &response);
      EXPECT_TRUE(status.ok()) << status.error_message();
      int seen = deepest.load();
      while (response.max_depth() > seen &&
             !deepest.compare_exchange_weak(seen, response.max_depth())) {
      }
    });
  }
  for (std::thread& t : threads) t.join();
  return deepest.load();
}

TEST(HostileCrash, TheDeepestTreesFromSeveralSessionsAtOnceEndNoProcess) {
  // 256 KiB stacks for the server's threads: a tree step takes about 140
  // bytes of stack, so a search that recursed on the RPC thread would end
  // the process near 1 900 levels.
  HostileServer server;
  server.Start({"--max_search_threads=2"}, int64_t{3} << 30, 256 << 10);
  v1::CreateSessionRequest tiger;
  tiger.set_domain("tiger");
  const v1::Session bystander = server.Create(tiger);
  v1::PlanRequest small;
  small.set_session_id(bystander.session_id());
  *small.mutable_time_budget() = TimeUtil::MillisecondsToDuration(100);

  // Each simulation adds one level (and rolls out to max_depth below it).
  v1::PlanRequest deep_budget;
  deep_budget.set_max_simulations(2600);
  *deep_budget.mutable_time_budget() = TimeUtil::SecondsToDuration(kSanitized ? 30 : 10);
  const std::vector<v1::Session> single = {server.Create(Chain(v1::POMCP, 1, "")),
                                           server.Create(Chain(v1::POMCPE, 1, ""))};
  EXPECT_GE(PlanAll(server, single, deep_budget), 2500);
  v1::PlanResponse response;
  EXPECT_TRUE(server.stub().Plan(server.Context().get(), small, &response).ok());

  // The parallel layouts, briefly.
  v1::PlanRequest brief;
  *brief.mutable_time_budget() = TimeUtil::MillisecondsToDuration(500);
  const std::vector<v1::Session> wide = {server.Create(Chain(v1::POMCPE, 2, "root_trees")),
                                         server.Create(Chain(v1::POMCP, 2, "shared_tree"))};
  EXPECT_GT(PlanAll(server, wide, brief), 10);

  // Walking and freeing such trees: Advance keeps the subtree, then the
  // belief, then delete frees it.
  for (const std::vector<v1::Session>* group : {&single, &wide}) {
    for (const v1::Session& s : *group) {
      v1::AdvanceRequest advance;
      advance.set_session_id(s.session_id());
      advance.set_action_index(0);
      advance.set_observation_index(0);
      v1::AdvanceResponse advanced;
      EXPECT_TRUE(server.stub().Advance(server.Context().get(), advance, &advanced).ok());
      v1::GetBeliefRequest belief;
      belief.set_session_id(s.session_id());
      v1::Belief b;
      EXPECT_TRUE(server.stub().GetBelief(server.Context().get(), belief, &b).ok());
      v1::DeleteSessionRequest del;
      del.set_session_id(s.session_id());
      v1::DeleteSessionResponse deleted;
      EXPECT_TRUE(server.stub().DeleteSession(server.Context().get(), del, &deleted).ok());
    }
  }
  ASSERT_TRUE(server.Answers()) << server.Log();
  EXPECT_TRUE(server.stub().Plan(server.Context().get(), small, &response).ok());
}

}  // namespace
}  // namespace hostile
}  // namespace pomcpe
