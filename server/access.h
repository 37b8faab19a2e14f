// Copyright 2026 The pomcpe Authors.
//
// Who may call what. A session belongs to whoever holds its token:
// CreateSession returns an unguessable id and token (128 bits each from the
// OS's CSPRNG), and every later call on the session must carry the token as
// gRPC metadata `pomcpe-session-token` (several values are allowed: a client
// that holds many sessions may send them all, which is how ListSessions knows
// the caller's). Optionally the whole server wants `authorization: Bearer T`
// on every Planner call (--auth_token_file). Secrets are compared in constant
// time.

#ifndef POMCPE_SERVER_ACCESS_H_
#define POMCPE_SERVER_ACCESS_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "grpcpp/server_context.h"

namespace pomcpe {

inline constexpr char kSessionTokenKey[] = "pomcpe-session-token";

// 128 random bits from std::random_device (getrandom on Linux), as 32 hex digits.
std::string NewSecret();

// Equal, in time that depends only on the lengths.
bool SameSecret(absl::string_view a, absl::string_view b);

// The session tokens a call carries.
std::vector<std::string> SessionTokens(const grpc::ServerContext& context);

// OK when the SHA-256 of one of `presented` is `token_sha256` (the server
// keeps only the hash); UNAUTHENTICATED when none was sent,
// PERMISSION_DENIED when the ones sent are all wrong.
absl::Status CheckSessionToken(const std::vector<std::string>& presented,
                               const std::string& token_sha256);

// OK when `server_token` is empty or the call carries
// `authorization: Bearer <server_token>`; UNAUTHENTICATED otherwise.
absl::Status CheckServerToken(const grpc::ServerContext& context,
                              const std::string& server_token);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_ACCESS_H_
