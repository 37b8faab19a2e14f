// Copyright 2026 The pomcpe Authors.
//
// Builds and starts a gRPC server for the planner service, with the standard
// health service (grpc.health.v1) and server reflection (v1alpha, all that
// gRPC 1.51 offers) turned on. Used by pomcpe-server and by the tests, which
// start it on 127.0.0.1:0.

#ifndef POMCPE_SERVER_SERVER_H_
#define POMCPE_SERVER_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/server.h"
#include "server/service.h"

namespace pomcpe {

struct RunningServer {
  std::unique_ptr<PlannerService> service;
  std::unique_ptr<grpc::Server> server;
  int port = 0;  // the bound port (useful with port 0)
};

// `address` is host:port; port 0 picks a free port. `threads` bounds the
// threads serving RPCs (0: gRPC's default).
absl::StatusOr<RunningServer> StartServer(const std::string& address, ServiceLimits limits,
                                          int threads = 0);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_SERVER_H_
