// Copyright 2026 The pomcpe Authors.
//
// Faults through the real server: a client that cancels a long Plan or walks
// away from a PlanStream, and a session that reaches its node limit. In each
// case the server stops searching promptly, answers the next call, and keeps
// the session usable. Loopback only; every call has a deadline.

#include <chrono>
#include <thread>

#include "domains/long_hallway.h"
#include "google/protobuf/util/time_util.h"
#include "gtest/gtest.h"
#include "tests/service_fixture.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;
using ::google::protobuf::util::TimeUtil;
using Clock = std::chrono::steady_clock;

class ServiceFaultsTest : public ServerFixture {
 protected:
  std::string Create() {
    v1::CreateSessionRequest request;
    request.set_domain("long_hallway");
    request.set_params("k1=2,k2=2");
    request.mutable_planner()->set_seed(9);
    return CreateSession(request).session_id();
  }
  v1::PlanRequest Long(const std::string& id) {
    v1::PlanRequest request;
    request.set_session_id(id);
    request.mutable_time_budget()->set_seconds(20);
    return request;
  }
  // A short Plan must answer at once: the session's lock was given back.
  void ExpectUsable(const std::string& id) {
    v1::PlanRequest request;
    request.set_session_id(id);
    request.set_max_simulations(200);
    v1::PlanResponse r;
    const auto start = Clock::now();
    grpc::Status s = stub_->Plan(Context(std::chrono::seconds(5)).get(), request, &r);
    EXPECT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(r.simulations(), 200);
    EXPECT_LT(Clock::now() - start, std::chrono::seconds(2));
  }
};

TEST_F(ServiceFaultsTest, ACancelledLongPlanStopsWithinMillisecondsAndTheSessionStillWorks) {
  const std::string id = Create();
  auto context = Context(std::chrono::seconds(30));
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    context->TryCancel();
  });
  v1::PlanResponse r;
  const auto start = Clock::now();
  grpc::Status s = stub_->Plan(context.get(), Long(id), &r);
  const auto took = Clock::now() - start;
  canceller.join();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_LT(took, std::chrono::seconds(2));  // not the 20 s budget
  // The server stops the search itself, not only the call: the next Plan on
  // the same session (which waits for the session's lock) answers at once.
  ExpectUsable(id);
}

TEST_F(ServiceFaultsTest, AClientThatLeavesAPlanStreamFreesTheSession) {
  const std::string id = Create();
  v1::PlanStreamRequest request;
  *request.mutable_plan() = Long(id);
  *request.mutable_report_interval() = TimeUtil::MillisecondsToDuration(20);
  auto context = Context(std::chrono::seconds(30));
  auto reader = stub_->PlanStream(context.get(), request);
  v1::PlanResponse first;
  ASSERT_TRUE(reader->Read(&first));
  EXPECT_FALSE(first.final());
  context->TryCancel();  // the client goes away mid-stream
  v1::PlanResponse rest;
  while (reader->Read(&rest)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  ExpectUsable(id);
}

TEST_F(ServiceFaultsTest, AFullTreeStillAnswersAndSaysItStoppedGrowing) {
  ServiceLimits limits;
  limits.max_nodes_per_session = 500;
  Start(limits);
  const std::string id = Create();
  v1::PlanRequest request;
  request.set_session_id(id);
  request.set_max_simulations(20000);
  v1::PlanResponse r;
  grpc::Status s = stub_->Plan(Context().get(), request, &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_TRUE(r.tree_full());
  EXPECT_LE(r.nodes(), 500 + 1);
  EXPECT_EQ(r.simulations(), 20000);
  // The recommendation is an action the search tried, named as its
  // statistics name it.
  const v1::ActionStatistics* best = nullptr;
  for (const v1::ActionStatistics& a : r.actions()) {
    if (a.action() == r.best_action()) best = &a;
  }
  ASSERT_NE(best, nullptr) << "best_action " << r.best_action() << " has no statistics";
  EXPECT_GT(best->visits(), 0);
  EXPECT_EQ(best->name(), r.best_action_name());
  // A session that did not reach the limit says so too.
  request.set_session_id(Create());
  request.set_max_simulations(10);
  ASSERT_TRUE(stub_->Plan(Context().get(), request, &r).ok());
  EXPECT_FALSE(r.tree_full());
}

// A call whose caller gave up while it waited for the session (behind a
// long Plan) does nothing when it gets the session: an Advance then applied
// would be applied again by the client's retry.
TEST_F(ServiceFaultsTest, ACallWhoseDeadlinePassedWhileItWaitedDoesNothing) {
  const std::string id = Create();
  v1::PlanRequest plan = Long(id);
  plan.mutable_time_budget()->set_seconds(1);
  std::thread busy([&] {
    v1::PlanResponse r;
    EXPECT_TRUE(stub_->Plan(Context().get(), plan, &r).ok());
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the Plan holds the session
  v1::AdvanceRequest advance;
  advance.set_session_id(id);
  advance.set_action_name("wait");
  // What waiting in room A facing north sees: a step the session would take.
  const LongHallway world(2, 2, /*start_at_e=*/false);
  advance.set_observation_index(world.ObservationOf(
      world.MakeState(LongHallway::kLeftHallway, 0, 0, LongHallway::kNorth)));
  v1::AdvanceResponse advanced;
  grpc::Status late = stub_->Advance(Context(std::chrono::milliseconds(200)).get(), advance,
                                     &advanced);
  EXPECT_EQ(late.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  busy.join();
  // By now the Advance has had the session; it must not have stepped.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  v1::ListSessionsRequest list;
  v1::ListSessionsResponse listed;
  ASSERT_TRUE(stub_->ListSessions(Context().get(), list, &listed).ok());
  ASSERT_EQ(listed.sessions_size(), 1);
  EXPECT_EQ(listed.sessions(0).steps(), 0);
}

// A deleted session's search stops at once and frees its core: rounds of
// create / long Plan / delete once kept every search and tree alive until
// its budget ran out.
TEST_F(ServiceFaultsTest, DeletingASessionStopsItsSearch) {
  const std::string id = Create();
  grpc::Status planned;
  Clock::time_point answered;
  std::thread search([&] {
    v1::PlanResponse r;
    planned = stub_->Plan(Context().get(), Long(id), &r);  // 20 s
    answered = Clock::now();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  v1::DeleteSessionRequest del;
  del.set_session_id(id);
  v1::DeleteSessionResponse deleted;
  const Clock::time_point asked = Clock::now();
  ASSERT_TRUE(stub_->DeleteSession(Context().get(), del, &deleted).ok());
  search.join();
  EXPECT_EQ(planned.error_code(), grpc::StatusCode::NOT_FOUND) << planned.error_message();
  EXPECT_NE(planned.error_message().find("deleted"), std::string::npos);
  EXPECT_LT(answered - asked, std::chrono::seconds(2));
  EXPECT_EQ(server_.service->sessions().size(), 0u);
}

// A client's long text must come back as our error, not as gRPC's refusal
// of an answer too big to send (the message once quoted the whole value).
TEST_F(ServiceFaultsTest, LongClientTextIsQuotedShortAndEscaped) {
  const std::string huge = std::string(16 << 10, 'x') + "\nforged log line";
  auto expect_short = [&](const grpc::Status& s, grpc::StatusCode code, const char* what) {
    EXPECT_EQ(s.error_code(), code) << what << ": " << s.error_message().substr(0, 200);
    EXPECT_LT(s.error_message().size(), 1024u) << what;
    EXPECT_EQ(s.error_message().find('\n'), std::string::npos) << what;
    EXPECT_NE(s.error_message().find("bytes"), std::string::npos) << what << ": the length is said";
  };
  v1::CreateSessionRequest bad_domain;
  bad_domain.set_domain(huge);
  v1::Session ignored;
  expect_short(stub_->CreateSession(Context().get(), bad_domain, &ignored),
               grpc::StatusCode::NOT_FOUND, "domain");
  // A short one with a newline: escaped, so it cannot start a line of its own.
  v1::CreateSessionRequest forged;
  forged.set_domain("x\nrpc method=Plan code=0");
  grpc::Status escaped = stub_->CreateSession(Context().get(), forged, &ignored);
  EXPECT_EQ(escaped.error_message().find('\n'), std::string::npos) << escaped.error_message();
  EXPECT_NE(escaped.error_message().find("x\\nrpc"), std::string::npos) << escaped.error_message();
  v1::CreateSessionRequest bad_params;
  bad_params.set_domain("tiger");
  bad_params.set_params(huge + "=1");
  expect_short(stub_->CreateSession(Context().get(), bad_params, &ignored),
               grpc::StatusCode::INVALID_ARGUMENT, "params");
  v1::GetBeliefRequest bad_id;
  bad_id.set_session_id(huge);
  v1::Belief belief;
  expect_short(stub_->GetBelief(Context().get(), bad_id, &belief), grpc::StatusCode::NOT_FOUND,
               "session id");
  v1::CreateSessionRequest tiger;
  tiger.set_domain("tiger");
  const v1::Session session = CreateSession(tiger);
  v1::AdvanceRequest bad_action;
  bad_action.set_session_id(session.session_id());
  bad_action.set_action_name(huge);
  bad_action.set_observation_index(0);
  v1::AdvanceResponse advanced;
  expect_short(stub_->Advance(Context().get(), bad_action, &advanced),
               grpc::StatusCode::INVALID_ARGUMENT, "action name");
}

TEST(ServerStartup, ASecondServerOnATakenPortFailsInsteadOfSharingIt) {
  absl::StatusOr<RunningServer> first = StartServer("127.0.0.1:0", ServiceLimits());
  ASSERT_TRUE(first.ok()) << first.status();
  absl::StatusOr<RunningServer> second =
      StartServer(absl::StrCat("127.0.0.1:", first->port), ServiceLimits());
  EXPECT_FALSE(second.ok()) << "both servers listen on port " << first->port;
  if (second.ok()) second->server->Shutdown();
  first->server->Shutdown();
}

}  // namespace
}  // namespace pomcpe
