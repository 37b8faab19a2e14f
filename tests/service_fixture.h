// Copyright 2026 The pomcpe Authors.
//
// A real pomcpe server on 127.0.0.1 with an ephemeral port, and a stub for it,
// for the service tests.

#ifndef POMCPE_TESTS_SERVICE_FIXTURE_H_
#define POMCPE_TESTS_SERVICE_FIXTURE_H_

#include <chrono>
#include <memory>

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

  static std::unique_ptr<grpc::ClientContext> Context(
      std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + timeout);
    return c;
  }

  RunningServer server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<pomcpe::v1::Planner::StubInterface> stub_;
};

}  // namespace pomcpe

#endif  // POMCPE_TESTS_SERVICE_FIXTURE_H_
