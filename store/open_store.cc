// Copyright 2026 The pomcpe Authors.

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "store/redis_store.h"
#include "store/session_store.h"
#include "store/sqlite_store.h"

namespace pomcpe {

absl::StatusOr<std::unique_ptr<SessionStore>> OpenSessionStore(
    absl::string_view spec, const SessionStoreOptions& options) {
  if (spec == "memory") return std::unique_ptr<SessionStore>();
  if (absl::StartsWith(spec, "sqlite:") && spec.size() > 7) {
    return OpenSqliteStore(std::string(spec.substr(7)), options);
  }
  if (absl::StartsWith(spec, "redis://") || absl::StartsWith(spec, "redis-sentinel://")) {
    return OpenRedisStore(std::string(spec), options);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "--session_store must be memory, sqlite:PATH, redis://HOST:PORT[/DB] or "
      "redis-sentinel://HOST:PORT[,HOST:PORT...]/MASTER_NAME[/DB], got '",
      spec, "'"));
}

}  // namespace pomcpe
