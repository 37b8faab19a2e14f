// Copyright 2026 The pomcpe Authors.
//
// Sessions belong to whoever holds their token, and a server started with an
// auth token wants it on every Planner call. Through the real server: a
// missing token is UNAUTHENTICATED, a wrong one PERMISSION_DENIED, neither
// changes the session, and ListSessions shows a caller only its own.

#include <chrono>
#include <set>
#include <string>

#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/service_fixture.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;

class ServiceAccessTest : public ServerFixture {
 protected:
  v1::Session Create() {
    v1::CreateSessionRequest request;
    request.set_domain("tiger");
    v1::Session session;
    grpc::Status s = stub_->CreateSession(Anonymous().get(), request, &session);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return session;
  }
  static std::unique_ptr<grpc::ClientContext> WithToken(const std::string& token) {
    auto c = Anonymous();
    c->AddMetadata("pomcpe-session-token", token);
    return c;
  }
  int Steps(const v1::Session& session) {
    v1::ListSessionsResponse r;
    EXPECT_TRUE(stub_->ListSessions(WithToken(session.session_token()).get(), {}, &r).ok());
    return r.sessions_size() == 1 ? r.sessions(0).steps() : -1;
  }
};

TEST_F(ServiceAccessTest, IdsAndTokensAreDistinct128BitSecrets) {
  std::set<std::string> seen;
  for (int i = 0; i < 20; ++i) {
    const v1::Session s = Create();
    EXPECT_EQ(s.session_id().size(), 32u);
    EXPECT_EQ(s.session_token().size(), 32u);
    EXPECT_TRUE(seen.insert(s.session_id()).second);
    EXPECT_TRUE(seen.insert(s.session_token()).second);
  }
}

TEST_F(ServiceAccessTest, EveryCallOnASessionWantsItsTokenAndAFailedOneChangesNothing) {
  const v1::Session mine = Create();
  const v1::Session other = Create();
  v1::AdvanceRequest advance;
  advance.set_session_id(mine.session_id());
  advance.set_action_name("listen");
  advance.set_observation_name("tiger_left");
  v1::PlanRequest plan;
  plan.set_session_id(mine.session_id());
  plan.set_max_simulations(50);
  v1::GetBeliefRequest belief;
  belief.set_session_id(mine.session_id());
  v1::DeleteSessionRequest remove;
  remove.set_session_id(mine.session_id());
  v1::PlanStreamRequest stream;
  *stream.mutable_plan() = plan;

  for (const bool wrong : {false, true}) {
    SCOPED_TRACE(wrong ? "another session's token" : "no token");
    const grpc::StatusCode want =
        wrong ? grpc::StatusCode::PERMISSION_DENIED : grpc::StatusCode::UNAUTHENTICATED;
    auto context = [&] { return wrong ? WithToken(other.session_token()) : Anonymous(); };
    v1::AdvanceResponse advanced;
    EXPECT_EQ(stub_->Advance(context().get(), advance, &advanced).error_code(), want);
    v1::PlanResponse planned;
    EXPECT_EQ(stub_->Plan(context().get(), plan, &planned).error_code(), want);
    v1::Belief b;
    EXPECT_EQ(stub_->GetBelief(context().get(), belief, &b).error_code(), want);
    v1::DeleteSessionResponse deleted;
    EXPECT_EQ(stub_->DeleteSession(context().get(), remove, &deleted).error_code(), want);
    auto c = context();
    auto reader = stub_->PlanStream(c.get(), stream);
    v1::PlanResponse ignored;
    while (reader->Read(&ignored)) {
    }
    EXPECT_EQ(reader->Finish().error_code(), want);
  }
  // Nothing happened to the session: no step taken, still there, and its
  // owner can use it.
  EXPECT_EQ(Steps(mine), 0);
  v1::AdvanceResponse advanced;
  grpc::Status s = stub_->Advance(WithToken(mine.session_token()).get(), advance, &advanced);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(Steps(mine), 1);
  v1::DeleteSessionResponse deleted;
  EXPECT_TRUE(stub_->DeleteSession(WithToken(mine.session_token()).get(), remove, &deleted).ok());
}

TEST_F(ServiceAccessTest, ListSessionsShowsACallerOnlyTheSessionsWhoseTokensItSends) {
  const v1::Session a = Create(), b = Create();
  Create();  // someone else's
  v1::ListSessionsResponse r;
  ASSERT_TRUE(stub_->ListSessions(Anonymous().get(), {}, &r).ok());
  EXPECT_EQ(r.sessions_size(), 0);
  ASSERT_TRUE(stub_->ListSessions(WithToken(a.session_token()).get(), {}, &r).ok());
  ASSERT_EQ(r.sessions_size(), 1);
  EXPECT_EQ(r.sessions(0).session_id(), a.session_id());
  auto both = WithToken(a.session_token());
  both->AddMetadata("pomcpe-session-token", b.session_token());
  r.Clear();
  ASSERT_TRUE(stub_->ListSessions(both.get(), {}, &r).ok());
  EXPECT_EQ(r.sessions_size(), 2);
}

TEST_F(ServiceAccessTest, AServerAuthTokenIsWantedOnEveryPlannerCallButNotForHealth) {
  ServiceLimits limits;
  limits.auth_token = "0123456789abcdef-server";
  Start(limits);
  v1::ListDomainsResponse domains;
  EXPECT_EQ(stub_->ListDomains(Anonymous().get(), {}, &domains).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  auto wrong = Anonymous();
  wrong->AddMetadata("authorization", "Bearer 0123456789abcdef-servex");
  EXPECT_EQ(stub_->ListDomains(wrong.get(), {}, &domains).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  v1::CreateSessionRequest create;
  create.set_domain("tiger");
  v1::Session session;
  EXPECT_EQ(stub_->CreateSession(Anonymous().get(), create, &session).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(server_.service->sessions().size(), 0u);
  auto right = Anonymous();
  right->AddMetadata("authorization", "Bearer 0123456789abcdef-server");
  EXPECT_TRUE(stub_->ListDomains(right.get(), {}, &domains).ok());
  // Health checks stay open, for load balancers and container runtimes.
  auto health = grpc::health::v1::Health::NewStub(channel_);
  grpc::health::v1::HealthCheckResponse status;
  EXPECT_TRUE(health->Check(Anonymous().get(), {}, &status).ok());
}

}  // namespace
}  // namespace pomcpe
