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

// TLS: PEM files. With cert and key the server speaks only TLS; with
// client_ca as well it requires and verifies a client certificate (mutual
// TLS). All empty: plaintext, for loopback and trusted networks.
struct TlsFiles {
  std::string cert;
  std::string key;
  std::string client_ca;
};

// `address` is host:port; port 0 picks a free port. `threads` bounds the
// threads serving RPCs (0: gRPC's default). INVALID_ARGUMENT / NOT_FOUND for
// unusable TLS files, UNAVAILABLE when the address cannot be bound.
absl::StatusOr<RunningServer> StartServer(const std::string& address, ServiceLimits limits,
                                          int threads = 0, const TlsFiles& tls = {});

}  // namespace pomcpe

#endif  // POMCPE_SERVER_SERVER_H_
