// Copyright 2026 The pomcpe Authors.
//
// Hostile clients, deadlines: no work outlives its caller. A call that
// cannot get its session before its deadline gives up then and changes
// nothing; a model load stops when its caller goes, its deadline passes,
// or SIGTERM's grace ends; deleting a session stops its search.

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <regex>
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

// About 145 bytes of model that expand to ten rows of T and O for each of
// 100 000 states, with value iteration at a discount of 0.9999 where the
// MDP rollout is asked for, after 32 MiB of comment: what a model may cost
// grows with its text's size (docs/hardening.md), and the padding buys the
// limits under which value iteration runs to convergence (about 2 000
// sweeps) and the load takes several seconds. The servers take
// kSlowModelLimit. Most of the load is value iteration, which stops within
// milliseconds of being asked; a parse stopped half-way frees what it built
// first, which takes longer. Each test checks the code it gets, so a model
// refused at once cannot pass for one whose load was stopped.
constexpr char kSlowModelLimit[] = "--max_model_bytes=134217728";
std::string SlowModel() {
  std::string padding;
  const std::string line = "#" + std::string(1022, '.') + "\n";
  for (int i = 0; i < 32 * 1024; ++i) padding += line;
  return padding + Preamble(100000, 10, 2, 0.9999) +
         "T: * : * : 0 0.5\nT: * : * : 1 0.5\nO: * : * : 0 1.0\nR: * : 0 : * : * 1\n";
}

v1::PlanRequest TimedPlan(const std::string& session, int ms) {
  v1::PlanRequest plan;
  plan.set_session_id(session);
  *plan.mutable_time_budget() = TimeUtil::MillisecondsToDuration(ms);
  return plan;
}

// The server's own duration for the last logged call of `method` that
// ended with one of `codes` (its --v=1 line), in ms; -1 when there is none.
double LoggedDuration(const std::string& log, const std::string& method,
                      const std::string& codes) {
  const std::regex line("rpc method=" + method + " session=\\S+ code=(?:" + codes +
                        ") duration_ms=([0-9.]+)");
  double ms = -1;
  for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it) {
    ms = std::stod((*it)[1].str());
  }
  return ms;
}

// A call that gave up at its deadline: the server names it DEADLINE_EXCEEDED
// (4) when its own copy of the deadline passes first, CANCELLED (1) when the
// client's cancellation at the same deadline reaches it first; the server's
// copy is the later by the time the request took to arrive.
constexpr char kGaveUp[] = "1|4";

// Runs a Plan of `ms` on `session` in the background.
std::thread PlanInBackground(HostileServer& server, const std::string& session, int ms,
                             grpc::Status* status) {
  return std::thread([&server, session, ms, status] {
    v1::PlanResponse response;
    *status = server.stub().Plan(server.Context().get(), TimedPlan(session, ms), &response);
  });
}

TEST(HostileDeadlines, CallsThatCannotGetTheirSessionInTimeGiveUpAtTheDeadlineAndChangeNothing) {
  HostileServer server;
  server.Start({"--v=1"});
  v1::CreateSessionRequest tiger;
  tiger.set_domain("tiger");
  const v1::Session session = server.Create(tiger);
  grpc::Status long_plan;
  std::thread busy = PlanInBackground(server, session.session_id(), 1500, &long_plan);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));

  v1::AdvanceRequest advance;
  advance.set_session_id(session.session_id());
  advance.set_action_name("listen");
  advance.set_observation_name("tiger_left");
  advance.set_step(0);
  v1::AdvanceResponse advanced;
  EXPECT_EQ(server.stub()
                .Advance(server.Context(std::chrono::milliseconds(300)).get(), advance, &advanced)
                .error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  v1::PlanResponse queued;
  EXPECT_EQ(server.stub()
                .Plan(server.Context(std::chrono::milliseconds(300)).get(),
                      TimedPlan(session.session_id(), 100), &queued)
                .error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  // Both gave up on the server at their deadline, not when the session
  // came free 1.1 s later.
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const std::string log = server.Log();
  const double advance_ms = LoggedDuration(log, "Advance", kGaveUp);
  const double plan_ms = LoggedDuration(log, "Plan", kGaveUp);
  EXPECT_GT(advance_ms, 250) << log;
  EXPECT_LT(advance_ms, 700) << log;
  EXPECT_GT(plan_ms, 250) << log;
  EXPECT_LT(plan_ms, 700) << log;
  busy.join();
  EXPECT_TRUE(long_plan.ok()) << long_plan.error_message();
  // The Advance that timed out was not applied: the same step applies now,
  // once.
  ASSERT_TRUE(server.stub().Advance(server.Context().get(), advance, &advanced).ok());
  EXPECT_EQ(advanced.steps(), 1);
}

TEST(HostileDeadlines, AModelLoadStopsAtItsCallersDeadlineAndUsesNoCpuAfter) {
  HostileServer server;
  server.Start({"--v=1", kSlowModelLimit});
  const double cpu_before = server.cpu_seconds();
  v1::Session session;
  const grpc::Status status = server.stub().CreateSession(
      server.Context(std::chrono::milliseconds(300)).get(), InlineModel(SlowModel()), &session);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  // Had the load gone on, it would have used 1.8 s of CPU by now.
  EXPECT_LT(server.cpu_seconds() - cpu_before, 1.2);
  const std::string log = server.Log();
  const double ms = LoggedDuration(log, "CreateSession", kGaveUp);
  // The server's part of the 300 ms (the 32 MiB text's transfer took the
  // rest, more or less as the machine is loaded); the load was under way
  // when it stopped: the parser names where it was.
  EXPECT_GT(ms, 0) << log;
  EXPECT_LT(ms, 900) << log;
  EXPECT_THAT(log, HasSubstr("(the model was loading, at <model_text>:"));
  EXPECT_TRUE(server.Answers());
}

// When, after a CreateSession of SlowModel() is sent, the server is loading
// it: the 32 MiB text's transfer takes up to about 150 ms, several times
// that in a sanitized build (whose generated code parses it instrumented).
constexpr std::chrono::milliseconds kWhileItLoads(kSanitized ? 1000 : 300);

TEST(HostileDeadlines, AModelLoadStopsWhenItsCallerCancels) {
  HostileServer server;
  server.Start({"--v=1", kSlowModelLimit});
  grpc::ClientContext context;
  std::thread cancel([&context] {
    std::this_thread::sleep_for(kWhileItLoads);
    context.TryCancel();
  });
  v1::Session session;
  const grpc::Status status =
      server.stub().CreateSession(&context, InlineModel(SlowModel()), &session);
  cancel.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::string log = server.Log();
  const double ms = LoggedDuration(log, "CreateSession", "1");
  // The server's part of the wait (the text's transfer took the rest); the
  // load was under way when it stopped: the parser names where it was.
  EXPECT_GT(ms, 0) << log;
  EXPECT_LT(ms, kWhileItLoads.count() + 600) << log;
  EXPECT_THAT(log, HasSubstr("the caller cancelled the call while its model loaded (the model "
                             "was loading, at <model_text>:"));
}

TEST(HostileDeadlines, AModelLoadWithoutADeadlineStopsAtTheServersLoadTimeLimit) {
  HostileServer server;
  server.Start({"--max_model_load_time=400ms", kSlowModelLimit});
  v1::Session session;
  auto context = std::make_unique<grpc::ClientContext>();  // no deadline
  const auto began = std::chrono::steady_clock::now();
  const grpc::Status status =
      server.stub().CreateSession(context.get(), InlineModel(SlowModel()), &session);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(),
              HasSubstr("longer to load than this server's limit of 400ms (--max_model_load_time)"));
  EXPECT_LT(std::chrono::steady_clock::now() - began, std::chrono::seconds(2));
}

TEST(HostileDeadlines, SigtermWhileAModelLoadsExitsWithinTheGrace) {
  HostileServer server;
  server.Start({kSlowModelLimit});
  grpc::Status status;
  std::thread create([&server, &status] {
    auto context = std::make_unique<grpc::ClientContext>();  // no deadline
    v1::Session session;
    status = server.stub().CreateSession(context.get(), InlineModel(SlowModel()), &session);
  });
  std::this_thread::sleep_for(kWhileItLoads);
  const auto signalled = std::chrono::steady_clock::now();
  server.process().Signal(SIGTERM);
  const int code = server.process().Wait();
  const auto exited = std::chrono::steady_clock::now();
  create.join();
  EXPECT_EQ(code, 0);
  // Two seconds of grace, then every call is cancelled: the load was still
  // running at the end of the grace, and then it stopped.
  EXPECT_GT(exited - signalled, std::chrono::milliseconds(1900));
  EXPECT_LT(exited - signalled, std::chrono::milliseconds(3000));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
}

TEST(HostileDeadlines, DeletingASessionStopsItsSearchAndFreesItsMemory) {
  HostileServer server;
  server.Start({"--max_sessions=2", "--v=1"});
  v1::CreateSessionRequest rocksample;
  rocksample.set_domain("rocksample");
  rocksample.set_params("n=11,k=11");
  // A first round warms the allocator; memory is compared after it, against
  // the size of that round's search (a tree the deletion must give back).
  const long rss_before = server.memory().rss_kib;
  long rss_searching = 0;
  std::vector<long> rss_after;  // after each round's deletion
  for (int round = 0; round < 6; ++round) {
    SCOPED_TRACE(round);
    const v1::Session session = server.Create(rocksample);
    grpc::Status planned;
    std::thread plan = PlanInBackground(server, session.session_id(), 1500, &planned);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (round == 0) rss_searching = server.memory().rss_kib;
    v1::DeleteSessionRequest request;
    request.set_session_id(session.session_id());
    v1::DeleteSessionResponse deleted;
    const auto began = std::chrono::steady_clock::now();
    ASSERT_TRUE(server.stub().DeleteSession(server.Context().get(), request, &deleted).ok());
    plan.join();
    EXPECT_LT(std::chrono::steady_clock::now() - began, std::chrono::milliseconds(700));
    EXPECT_EQ(planned.error_code(), grpc::StatusCode::NOT_FOUND) << planned.error_message();
    rss_after.push_back(server.memory().rss_kib);
  }
  v1::ListSessionsResponse listed;
  ASSERT_TRUE(server.stub().ListSessions(server.Context().get(), {}, &listed).ok());
  EXPECT_EQ(listed.sessions_size(), 0);
  // Five more searches' trees did not stay: the least memory held after any
  // of the last three rounds is within two of the first round's searches
  // (and 40 MiB) of what was held after the first. A tree that stayed each
  // round would raise every later round's; the allocator's per-thread arenas
  // raise single rounds (by up to a search's size, more on a loaded machine).
  // (A sanitizer's allocator keeps freed memory in quarantine.)
  if (!kSanitized) {
    const long search = rss_searching - rss_before;
    const long added = *std::min_element(rss_after.end() - 3, rss_after.end()) - rss_after[0];
    EXPECT_LT(added, std::max(40L * 1024, 2 * search))
        << "KiB; one search took " << search << " KiB";
  }
}

}  // namespace
}  // namespace hostile
}  // namespace pomcpe
