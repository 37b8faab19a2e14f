// Copyright 2026 The pomcpe Authors.
//
// A real pomcpe server on 127.0.0.1 with an ephemeral port, and a client of it,
// for the service tests.

#ifndef POMCPE_TESTS_SERVICE_FIXTURE_H_
#define POMCPE_TESTS_SERVICE_FIXTURE_H_

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "server/server.h"

namespace pomcpe {

class ServerFixture : public ::testing::Test {
 protected:
  // Restarting replaces the server (TearDown stops the last one).
  void Start(ServiceLimits limits = {}) {
    if (server_.server != nullptr) Stop();
    auto running = StartServer("127.0.0.1:0", limits);
    ASSERT_TRUE(running.ok()) << running.status();
    server_ = *std::move(running);
    channel_ = grpc::CreateChannel(absl::StrCat("127.0.0.1:", server_.port),
                                   grpc::InsecureChannelCredentials());
    stub_ = pomcpe::v1::Planner::NewStub(channel_);
  }
  void SetUp() override { Start(); }
  void TearDown() override { Stop(); }
  void Stop() {
    server_.server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
    server_.server->Wait();
    server_ = RunningServer();
  }

  // A context with a deadline that carries the tokens of every session this
  // test created through Remember() (server/access.h allows several).
  std::unique_ptr<grpc::ClientContext> Context(
      std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    auto c = Anonymous(timeout);
    std::lock_guard<std::mutex> lock(tokens_mu_);
    for (const std::string& t : tokens_) c->AddMetadata("pomcpe-session-token", t);
    return c;
  }
  // The same without any token.
  static std::unique_ptr<grpc::ClientContext> Anonymous(
      std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + timeout);
    return c;
  }
  void Remember(const pomcpe::v1::Session& session) {
    std::lock_guard<std::mutex> lock(tokens_mu_);
    if (!session.session_token().empty()) tokens_.push_back(session.session_token());
  }
  // Creates a session that must succeed (a failure is reported, and the
  // Session returned is empty), and remembers its token.
  pomcpe::v1::Session CreateSession(const pomcpe::v1::CreateSessionRequest& request) {
    pomcpe::v1::Session session;
    grpc::Status s = stub_->CreateSession(Context().get(), request, &session);
    EXPECT_TRUE(s.ok()) << s.error_message();
    Remember(session);
    return session;
  }

  std::mutex tokens_mu_;
  std::vector<std::string> tokens_;
  RunningServer server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<pomcpe::v1::Planner::StubInterface> stub_;
};

}  // namespace pomcpe

#endif  // POMCPE_TESTS_SERVICE_FIXTURE_H_
