// Copyright 2026 The pomcpe Authors.
//
// A SessionStore on a Redis server (through Debian's hiredis), shared by
// every replica. A session is one hash, pomcpe:session:ID, with fields
// version, last_write, spec, state and token_hash, and its token's index
// pomcpe:token:HASH -> ID; both expire idle_timeout after their last write,
// so Redis itself removes idle sessions. The writes are Lua scripts, so a
// compare-and-swap is atomic on the server.
//
// Connections are pooled; one that fails is dropped, the call returns
// UNAVAILABLE naming the store, and the next call connects anew, so the
// server recovers by itself when Redis is back. With Sentinel
// (redis-sentinel://) the primary is the one the sentinels name, asked for
// again when it stops answering or answers READONLY (store/redis_primary.h).
// Each write is acknowledged only once SessionStoreOptions::replicas
// replicas hold it (WAIT), so a failover that promotes one of them loses no
// acknowledged write. Durability on one machine is Redis's own: run it with
// appendonly yes.

#ifndef POMCPE_STORE_REDIS_STORE_H_
#define POMCPE_STORE_REDIS_STORE_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "store/session_store.h"

namespace pomcpe {

// `url` is redis://HOST:PORT[/DB] or
// redis-sentinel://HOST:PORT[,HOST:PORT...]/MASTER_NAME[/DB].
// INVALID_ARGUMENT for another form. Does not connect: the first call does
// (a replica may start before Redis).
absl::StatusOr<std::unique_ptr<SessionStore>> OpenRedisStore(const std::string& url,
                                                             const SessionStoreOptions& options);

}  // namespace pomcpe

#endif  // POMCPE_STORE_REDIS_STORE_H_
