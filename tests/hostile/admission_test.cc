// Copyright 2026 The pomcpe Authors.
//
// Admission under concurrency: 200 CreateSessions at once against
// --max_sessions=50. With a session store the limit bounds memory only (an
// idle session leaves memory for the store), so every one is admitted, and
// every session is then served; without one the cap is exact: 50 admitted,
// 150 refused RESOURCE_EXHAUSTED naming the flag. The check and the room
// it makes must be one step: made separately, concurrent creates took each
// other's room (81 admitted of 200, with a store).

#include <map>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/hostile/hostile_server.h"

namespace pomcpe::hostile {
namespace {

using ::testing::HasSubstr;

constexpr int kCreates = 200;
constexpr int kMaxSessions = 50;

struct Outcome {
  std::map<grpc::StatusCode, int> codes;
  std::vector<v1::Session> created;
  std::string refusal;  // one refusal's message
};

// Every CreateSession sent before any answer is read, on one channel.
Outcome CreateAtOnce(HostileServer& server) {
  v1::CreateSessionRequest request;
  request.set_domain("tiger");
  request.mutable_planner()->set_particles(200);
  struct Call {
    grpc::ClientContext context;
    v1::Session session;
    grpc::Status status;
    std::unique_ptr<grpc::ClientAsyncResponseReader<v1::Session>> reader;
  };
  grpc::CompletionQueue queue;
  std::vector<std::unique_ptr<Call>> calls;
  for (int i = 0; i < kCreates; ++i) {
    auto call = std::make_unique<Call>();
    call->context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    call->reader = server.stub().AsyncCreateSession(&call->context, request, &queue);
    call->reader->Finish(&call->session, &call->status, call.get());
    calls.push_back(std::move(call));
  }
  Outcome out;
  for (int i = 0; i < kCreates; ++i) {
    void* tag = nullptr;
    bool ok = false;
    if (!queue.Next(&tag, &ok)) break;
    Call* call = static_cast<Call*>(tag);
    ++out.codes[call->status.error_code()];
    if (call->status.ok()) out.created.push_back(call->session);
    if (call->status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
      out.refusal = call->status.error_message();
    }
  }
  queue.Shutdown();
  void* tag;
  bool ok;
  while (queue.Next(&tag, &ok)) {
  }
  return out;
}

TEST(HostileAdmission, WithAStoreEveryConcurrentCreateIsAdmittedAndServed) {
  HostileServer server;
  server.Start({absl::StrCat("--max_sessions=", kMaxSessions)});  // SQLite in its state dir
  Outcome out = CreateAtOnce(server);
  EXPECT_EQ(out.codes[grpc::StatusCode::OK], kCreates) << out.refusal;
  // Memory holds at most the limit; the rest come back from the store.
  for (const v1::Session& s : {out.created.front(), out.created.back()}) {
    v1::PlanRequest plan;
    plan.set_session_id(s.session_id());
    plan.set_max_simulations(100);
    v1::PlanResponse response;
    auto context = server.Context();
    context->AddMetadata("pomcpe-session-token", s.session_token());
    const grpc::Status planned = server.stub().Plan(context.get(), plan, &response);
    EXPECT_TRUE(planned.ok()) << planned.error_message();
  }
  EXPECT_TRUE(server.Answers());
}

TEST(HostileAdmission, WithoutAStoreTheCapIsExact) {
  HostileServer server;
  server.Start({absl::StrCat("--max_sessions=", kMaxSessions), "--session_store=memory"});
  Outcome out = CreateAtOnce(server);
  EXPECT_EQ(out.codes[grpc::StatusCode::OK], kMaxSessions);
  EXPECT_EQ(out.codes[grpc::StatusCode::RESOURCE_EXHAUSTED], kCreates - kMaxSessions);
  EXPECT_THAT(out.refusal, HasSubstr("--max_sessions"));
  EXPECT_TRUE(server.Answers());
}

}  // namespace
}  // namespace pomcpe::hostile
