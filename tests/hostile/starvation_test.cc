// Copyright 2026 The pomcpe Authors.
//
// Hostile clients, isolation: a client that opens streams and stops reading
// them, or one that keeps many sessions searching, cannot take the cores
// from another session; a search that got too little of them says so.

#include <atomic>
#include <chrono>
#include <memory>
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
using ::testing::HasSubstr;

v1::CreateSessionRequest Tiger(uint64_t seed) {
  v1::CreateSessionRequest request;
  request.set_domain("tiger");
  request.mutable_planner()->set_seed(seed);
  return request;
}

v1::PlanRequest TimedPlan(const std::string& session, int ms) {
  v1::PlanRequest plan;
  plan.set_session_id(session);
  *plan.mutable_time_budget() = TimeUtil::MillisecondsToDuration(ms);
  return plan;
}

// A client that reads the first message of a long PlanStream and then no
// more, on a connection whose window it keeps small.
struct StalledReader {
  std::unique_ptr<v1::Planner::Stub> stub;
  std::unique_ptr<grpc::ClientContext> context;
  std::unique_ptr<grpc::ClientReader<v1::PlanResponse>> reader;
};

StalledReader Stall(HostileServer& server, const std::string& session) {
  grpc::ChannelArguments args;
  args.SetInt("grpc.http2.lookahead_bytes", 1024);
  args.SetInt("grpc.http2.bdp_probe", 0);
  StalledReader r;
  r.stub = server.NewStub(args);
  r.context = server.Context(std::chrono::seconds(60));
  v1::PlanStreamRequest request;
  *request.mutable_plan() = TimedPlan(session, 20000);
  *request.mutable_report_interval() = TimeUtil::MillisecondsToDuration(1);
  r.reader = r.stub->PlanStream(r.context.get(), request);
  v1::PlanResponse first;
  EXPECT_TRUE(r.reader->Read(&first));
  return r;
}

TEST(HostileStarvation, StreamsWhoseClientsStopReadingHoldNoCoreAndAreCancelled) {
  HostileServer server;
  server.Start({"--search_slots=2", "--stalled_stream_timeout=1s"});
  const v1::Session victim = server.Create(Tiger(1));
  v1::PlanResponse alone;
  ASSERT_TRUE(server.stub().Plan(server.Context().get(), TimedPlan(victim.session_id(), 200),
                                 &alone).ok());

  // As many stalled streams as search slots.
  std::vector<v1::Session> stalled_sessions = {server.Create(Tiger(2)), server.Create(Tiger(3))};
  std::vector<StalledReader> stalled;
  for (const v1::Session& s : stalled_sessions) stalled.push_back(Stall(server, s.session_id()));
  // Their windows fill within milliseconds; give them time to block.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  v1::PlanResponse beside;
  const grpc::Status planned = server.stub().Plan(
      server.Context().get(), TimedPlan(victim.session_id(), 200), &beside);
  ASSERT_TRUE(planned.ok()) << planned.error_message();
  EXPECT_FALSE(beside.stopped_early());
  // Alone it ran the whole budget on a core; beside the stalled streams too.
  EXPECT_GT(beside.simulations(), alone.simulations() / 3)
      << beside.simulations() << " beside the stalled streams, " << alone.simulations()
      << " alone";
  EXPECT_GT(TimeUtil::DurationToMilliseconds(beside.search_time()), 100);
  v1::AdvanceRequest advance;
  advance.set_session_id(victim.session_id());
  advance.set_action_name("listen");
  advance.set_observation_name("tiger_left");
  v1::AdvanceResponse advanced;
  EXPECT_TRUE(server.stub()
                  .Advance(server.Context(std::chrono::seconds(3)).get(), advance, &advanced)
                  .ok());

  // A second after a message stopped moving, the streams are cancelled and
  // their sessions free again.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  for (StalledReader& r : stalled) {
    v1::PlanResponse rest;
    while (r.reader->Read(&rest)) {
    }
    EXPECT_EQ(r.reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  }
  for (const v1::Session& s : stalled_sessions) {
    v1::PlanResponse again;
    EXPECT_TRUE(server.stub()
                    .Plan(server.Context(std::chrono::seconds(2)).get(),
                          TimedPlan(s.session_id(), 50), &again)
                    .ok());
  }
  EXPECT_THAT(server.Log(), HasSubstr("the client read nothing for 1s; the stream was cancelled"));
}

TEST(HostileStarvation, ManySessionsOfOneClientLeaveAnotherItsShareAndAStarvedPlanSaysSo) {
  HostileServer server;
  server.Start({"--search_slots=2"});
  constexpr int kGreedy = 6;
  std::vector<v1::Session> greedy;
  for (int i = 0; i < kGreedy; ++i) greedy.push_back(server.Create(Tiger(10 + i)));
  const v1::Session other = server.Create(Tiger(99));
  std::vector<std::thread> threads;
  std::atomic<int> greedy_ok{0};
  for (const v1::Session& s : greedy) {
    threads.emplace_back([&server, &greedy_ok, id = s.session_id()] {
      v1::PlanResponse r;
      if (server.stub().Plan(server.Context().get(), TimedPlan(id, 1000), &r).ok()) ++greedy_ok;
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  v1::PlanResponse response;
  const grpc::Status status =
      server.stub().Plan(server.Context().get(), TimedPlan(other.session_id(), 1000), &response);
  for (std::thread& t : threads) t.join();
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(greedy_ok.load(), kGreedy);
  // Seven searches on two cores: a fair share is 2/7 of the budget on a
  // core, 286 ms; at least half of it.
  const int64_t on_core = TimeUtil::DurationToMilliseconds(response.search_time());
  EXPECT_GT(on_core, 143);
  // Less than half of its budget on a core: it says it was cut short, with
  // the simulations it did run.
  EXPECT_LT(on_core, 500);
  EXPECT_TRUE(response.stopped_early());
  EXPECT_GT(response.simulations(), 0);
}

TEST(HostileStarvation, AStreamEndsWithItsBudgetAndNoneMayAskForMoreThanTheServerAllows) {
  HostileServer server;
  server.Start({"--max_budget=2s"});
  const v1::Session session = server.Create(Tiger(5));
  v1::PlanStreamRequest request;
  *request.mutable_plan() = TimedPlan(session.session_id(), 2001);
  auto context = server.Context();
  auto refused = server.stub().PlanStream(context.get(), request);
  v1::PlanResponse message;
  EXPECT_FALSE(refused->Read(&message));
  const grpc::Status status = refused->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("--max_budget"));

  *request.mutable_plan() = TimedPlan(session.session_id(), 300);
  context = server.Context();
  const auto began = std::chrono::steady_clock::now();
  auto stream = server.stub().PlanStream(context.get(), request);
  bool final = false;
  while (stream->Read(&message)) final = message.final();
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_TRUE(final);
  EXPECT_LT(std::chrono::steady_clock::now() - began, std::chrono::milliseconds(600));
}

}  // namespace
}  // namespace hostile
}  // namespace pomcpe
