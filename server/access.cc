// Copyright 2026 The pomcpe Authors.

#include "server/access.h"

#include <random>

#include "absl/strings/str_format.h"
#include "port/mutex.h"
#include "server/digest.h"

namespace pomcpe {
namespace {

std::vector<std::string> Values(const grpc::ServerContext& context, const char* key) {
  std::vector<std::string> out;
  const auto& metadata = context.client_metadata();
  for (auto [it, end] = metadata.equal_range(key); it != end; ++it) {
    out.emplace_back(it->second.data(), it->second.size());
  }
  return out;
}

}  // namespace

std::string NewSecret() {
  // One device for every thread, whose reads are not thread-safe: the lock
  // serialises them.
  static Mutex mu;
  static std::random_device device;
  MutexLock lock(&mu);
  std::string secret;
  for (int i = 0; i < 4; ++i) absl::StrAppendFormat(&secret, "%08x", device());
  return secret;
}

bool SameSecret(absl::string_view a, absl::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::vector<std::string> SessionTokens(const grpc::ServerContext& context) {
  return Values(context, kSessionTokenKey);
}

absl::Status CheckSessionToken(const std::vector<std::string>& presented,
                               const std::string& token_sha256) {
  if (presented.empty()) {
    return absl::UnauthenticatedError(absl::StrFormat(
        "this call needs the session's token (from CreateSession) in metadata '%s'; the CLI "
        "takes the session as the handle ID:TOKEN that `pomcpe create` prints",
        kSessionTokenKey));
  }
  bool match = false;
  for (const std::string& p : presented) match |= SameSecret(Sha256(p), token_sha256);
  if (!match) return absl::PermissionDeniedError("wrong session token for this session");
  return absl::OkStatus();
}

absl::Status CheckServerToken(const grpc::ServerContext& context,
                              const std::string& server_token) {
  if (server_token.empty()) return absl::OkStatus();
  bool match = false;
  for (const std::string& value : Values(context, "authorization")) {
    constexpr absl::string_view kBearer = "Bearer ";
    if (absl::string_view(value).substr(0, kBearer.size()) == kBearer) {
      match |= SameSecret(absl::string_view(value).substr(kBearer.size()), server_token);
    }
  }
  if (!match) {
    return absl::UnauthenticatedError(
        "this server wants 'authorization: Bearer <token>' on every call (--auth_token_file)");
  }
  return absl::OkStatus();
}

}  // namespace pomcpe
