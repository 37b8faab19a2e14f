// Copyright 2026 The pomcpe Authors.
//
// A client of one server address for the tests that start server processes
// (client/connection.h), without retries: the tests see every error.

#ifndef POMCPE_TESTS_TEST_CLIENT_H_
#define POMCPE_TESTS_TEST_CLIENT_H_

#include <memory>
#include <string>

#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "pomcpe/client/connection.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"

namespace pomcpe {

class Client {
 public:
  explicit Client(const std::string& address) {
    ConnectionOptions options;
    options.address = address;
    options.timeout = absl::Seconds(30);
    options.retry_for = absl::ZeroDuration();
    connection_ = *Connection::Open(options);
  }
  // A context carrying `token` (none when empty).
  std::unique_ptr<grpc::ClientContext> Context(const std::string& token = "") const {
    return connection_->Context({token});
  }
  v1::Planner::StubInterface* operator->() { return &connection_->api(); }

 private:
  std::unique_ptr<Connection> connection_;
};

}  // namespace pomcpe

#endif  // POMCPE_TESTS_TEST_CLIENT_H_
