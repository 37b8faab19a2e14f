// Copyright 2026 The pomcpe Authors.
//
// Connection::Retry, the rule every client call that may be repeated goes
// through: which codes are tried again, for how long, and that everything
// else comes back at once. The calls are stand-ins that answer a scripted
// status; no server is needed (a channel connects only when used).

#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "absl/time/time.h"
#include "gtest/gtest.h"
#include "pomcpe/client/connection.h"

namespace pomcpe {
namespace {

std::unique_ptr<Connection> Open(absl::Duration retry_for) {
  ConnectionOptions options;
  options.address = "127.0.0.1:1";
  options.retry_for = retry_for;
  absl::StatusOr<std::unique_ptr<Connection>> connection = Connection::Open(options);
  EXPECT_TRUE(connection.ok()) << connection.status();
  return *std::move(connection);
}

// Answers each of `script` in turn, then OK; counts the tries.
struct Scripted {
  std::vector<grpc::Status> script;
  int tries = 0;
  grpc::Status operator()(grpc::ClientContext*) {
    const size_t i = static_cast<size_t>(tries++);
    return i < script.size() ? script[i] : grpc::Status::OK;
  }
};

TEST(ClientRetry, UnavailableAndAProxysCancellationAreTriedAgainUntilTheCallIsServed) {
  std::unique_ptr<Connection> connection = Open(absl::Seconds(10));
  Scripted call{{grpc::Status(grpc::StatusCode::UNAVAILABLE, "replica gone"),
                 grpc::Status(grpc::StatusCode::CANCELLED, "CANCELLED"),
                 grpc::Status(grpc::StatusCode::UNAVAILABLE, "store failing over")}};
  const grpc::Status status = connection->Retry({}, std::ref(call));
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(call.tries, 4);
}

TEST(ClientRetry, EveryOtherCodeComesBackAtOnce) {
  std::unique_ptr<Connection> connection = Open(absl::Seconds(10));
  for (grpc::StatusCode code :
       {grpc::StatusCode::INVALID_ARGUMENT, grpc::StatusCode::NOT_FOUND,
        grpc::StatusCode::FAILED_PRECONDITION, grpc::StatusCode::RESOURCE_EXHAUSTED,
        grpc::StatusCode::DEADLINE_EXCEEDED, grpc::StatusCode::INTERNAL,
        grpc::StatusCode::ABORTED, grpc::StatusCode::UNAUTHENTICATED}) {
    Scripted call{{grpc::Status(code, "no")}};
    EXPECT_EQ(connection->Retry({}, std::ref(call)).error_code(), code);
    EXPECT_EQ(call.tries, 1) << code;
  }
}

TEST(ClientRetry, GivesUpAfterRetryForWithTheLastStatusAndZeroNeverRetries) {
  std::unique_ptr<Connection> connection = Open(absl::Milliseconds(300));
  Scripted forever{std::vector<grpc::Status>(1000, grpc::Status(grpc::StatusCode::UNAVAILABLE,
                                                                "still gone"))};
  const auto began = std::chrono::steady_clock::now();
  const grpc::Status status = connection->Retry({}, std::ref(forever));
  const auto took = std::chrono::steady_clock::now() - began;
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(status.error_message(), "still gone");
  EXPECT_GE(took, std::chrono::milliseconds(300));
  EXPECT_LT(took, std::chrono::seconds(2));
  EXPECT_GT(forever.tries, 2);

  std::unique_ptr<Connection> once = Open(absl::ZeroDuration());
  Scripted call{{grpc::Status(grpc::StatusCode::UNAVAILABLE, "gone")}};
  EXPECT_EQ(once->Retry({}, std::ref(call)).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(call.tries, 1);
}

}  // namespace
}  // namespace pomcpe
