// Copyright 2026 The pomcpe Authors.
//
// What every C++ client of pomcpe-server needs (the CLI, the load
// generator, the tests, and a remote agent through the installed library
// pomcpe::client, with pomcpe/client/session.h): a channel with its
// credentials, call contexts that carry the server's auth token and session
// tokens, session handles ("ID:TOKEN"), and retries of UNAVAILABLE, so that
// a client rides through a replica's death or a store that is briefly away.

#ifndef POMCPE_CLIENT_CONNECTION_H_
#define POMCPE_CLIENT_CONNECTION_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"

namespace pomcpe {

struct ConnectionOptions {
  std::string address = "127.0.0.1:50051";
  // PEM files: with tls_ca the channel speaks TLS and verifies the server;
  // with tls_cert and tls_key too it presents a client certificate.
  std::string tls_ca;
  std::string tls_cert;
  std::string tls_key;
  // The server's --auth_token_file token ("" for none).
  std::string auth_token;
  absl::Duration timeout = absl::Seconds(120);  // each call's deadline
  bool wait_for_server = false;  // an unreachable server is waited for, up to timeout
  // A TCP connection of its own, not shared with other Connections to the
  // same address (gRPC shares them by default), as separate agents have.
  bool own_connection = false;
  // How long calls that fail UNAVAILABLE (or CANCELLED by a proxy) are
  // retried, with backoff (zero: never). Longer than a Redis Sentinel failover with one failed election
  // (down-after 1 s, a second election 2 x failover-timeout 5 s later, the
  // promotion about 1.3 s): docs/deploying.md has the measurements.
  absl::Duration retry_for = absl::Seconds(30);
};

// A session as clients name it: "ID:TOKEN", what `pomcpe create` prints.
struct SessionHandle {
  std::string id;
  std::string token;

  static SessionHandle Of(const pomcpe::v1::Session& session) {
    return {session.session_id(), session.session_token()};
  }
  // "ID:TOKEN" -> handle; an id alone gets an empty token (and the server's
  // UNAUTHENTICATED).
  static SessionHandle Parse(const std::string& text);
  std::string ToString() const { return id + ":" + token; }
};

class Connection {
 public:
  // INVALID_ARGUMENT when a TLS file cannot be read.
  static absl::StatusOr<std::unique_ptr<Connection>> Open(const ConnectionOptions& options);

  pomcpe::v1::Planner::StubInterface& api() { return *api_; }
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }
  const ConnectionOptions& options() const { return options_; }

  // A context whose deadline is the timeout from now, carrying the auth
  // token and `session_tokens`.
  std::unique_ptr<grpc::ClientContext> Context(
      const std::vector<std::string>& session_tokens = {}) const;

  // Runs `call` with a fresh Context(session_tokens) until it returns a
  // status that is not Retryable or retry_for has passed since the first
  // try; waits 50 ms, doubling to 1 s, with jitter, between tries. Only for
  // calls that are safe to repeat: Plan, GetBelief, Advance with its step.
  grpc::Status Retry(const std::vector<std::string>& session_tokens,
                     const std::function<grpc::Status(grpc::ClientContext*)>& call) const;

  // UNAVAILABLE (a replica or store away), and CANCELLED, which a call of
  // Retry's never causes itself (a proxy reset the stream: a replica shut
  // down under it).
  static bool Retryable(grpc::StatusCode code);

 private:
  Connection(ConnectionOptions options, std::shared_ptr<grpc::Channel> channel);

  const ConnectionOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<pomcpe::v1::Planner::StubInterface> api_;
};

}  // namespace pomcpe

#endif  // POMCPE_CLIENT_CONNECTION_H_
