// Copyright 2026 The pomcpe Authors.
//
// Where sessions outlive the process: a store of opaque records by session
// id, shared by every replica that opens the same store. The store knows
// nothing of planners or gRPC; server/session_record.h says what the bytes
// are.
//
// A record has two parts: the spec, written once when the session is
// created (what recreates it: the request, the model text), and the state,
// replaced at each real step (the belief, the generator, the history). Each
// state write is a compare-and-swap on the record's version, so that two
// replicas can never both apply step k of one session: the one that loses
// sees ABORTED, reloads, and answers from what the winner stored.
//
// Errors: NOT_FOUND for an id the store does not hold; ABORTED for a lost
// compare-and-swap; ALREADY_EXISTS for an Insert of an id it holds;
// UNAVAILABLE when the store cannot be reached or refuses (a Redis that went
// away, a locked or read-only SQLite file); DATA_LOSS for a record that
// does not read back. A store recovers by itself: after UNAVAILABLE the
// next call tries again (Redis reconnects). Every failure of the store
// itself is marked MarkSessionStore (port/status_reason.h) and names the
// store by its role, "the server's session store", never by its path or
// address, for its message may reach a client: name() has those, and the
// server logs them together. OpenSessionStore's errors, which only the
// operator starting the server reads, name it.
//
// Thread safety: every method may be called from any thread at once.

#ifndef POMCPE_STORE_SESSION_STORE_H_
#define POMCPE_STORE_SESSION_STORE_H_

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace pomcpe {

struct StoredSession {
  int64_t version = 0;  // 0 at Insert, +1 at each CompareAndSwap
  std::string spec;     // empty from LoadState
  std::string state;
  absl::Time last_write;  // Insert, CompareAndSwap or Touch, by the writer's clock
};

class SessionStore {
 public:
  virtual ~SessionStore() = default;

  // How the store was named ("sqlite:/var/lib/pomcpe/sessions.db",
  // "redis://127.0.0.1:6379/0"), for messages; never holds a password.
  virtual const std::string& name() const = 0;

  // Stores a new record at version 0. `token_hash` indexes it for
  // SessionForToken.
  virtual absl::Status Insert(absl::string_view id, absl::string_view token_hash,
                              absl::string_view spec, absl::string_view state,
                              absl::Time now) = 0;
  virtual absl::StatusOr<StoredSession> Load(absl::string_view id) = 0;
  // Load without the spec: what a replica whose copy is stale needs.
  virtual absl::StatusOr<StoredSession> LoadState(absl::string_view id) = 0;
  virtual absl::StatusOr<int64_t> Version(absl::string_view id) = 0;
  // Replaces the state and advances the version to expected_version + 1 if
  // the stored version is expected_version; ABORTED (nothing written) if it
  // is not.
  virtual absl::Status CompareAndSwap(absl::string_view id, absl::string_view token_hash,
                                      int64_t expected_version, absl::string_view state,
                                      absl::Time now) = 0;
  // Sets last_write, so that a session in use without real steps is not
  // taken for idle.
  virtual absl::Status Touch(absl::string_view id, absl::string_view token_hash,
                             absl::Time now) = 0;
  virtual absl::Status Delete(absl::string_view id) = 0;
  // The id of the session whose token hashes to `token_hash` (NOT_FOUND if
  // none): how ListSessions finds a caller's sessions that no replica holds.
  virtual absl::StatusOr<std::string> SessionForToken(absl::string_view token_hash) = 0;
  // Deletes the records last written before `cutoff`; returns how many.
  // A store that expires records by itself (Redis, whose keys carry the idle
  // timeout) returns 0.
  virtual absl::StatusOr<int64_t> DeleteIdle(absl::Time cutoff) = 0;
  // Records held and the bytes they take, for benchmarks and operators.
  struct Usage {
    int64_t records = 0;
    int64_t bytes = 0;
  };
  virtual absl::StatusOr<Usage> Measure() = 0;
};

struct SessionStoreOptions {
  // The Redis password (AUTH); empty: none.
  std::string password;
  // Redis keys expire this long after their last write (zero: never).
  absl::Duration idle_timeout = absl::ZeroDuration();
  // How long one call may wait for the store.
  absl::Duration timeout = absl::Seconds(2);
  // Redis: replicas that must hold each write (CreateSession's, Advance's,
  // DeleteSession's) before it is acknowledged, asked with WAIT for at
  // most `replica_timeout`. -1: 1 with Sentinel, 0 with a single Redis.
  int replicas = -1;
  absl::Duration replica_timeout = absl::Seconds(1);
};

// Opens the store `spec` names:
//   memory                  no store: sessions live in the process only (null)
//   sqlite:PATH             an SQLite file (created mode 0600), WAL mode
//   redis://HOST:PORT[/DB]  a Redis server shared by every replica
//   redis-sentinel://HOST:PORT[,HOST:PORT...]/MASTER_NAME[/DB]
//                           the Redis primary that these sentinels name,
//                           followed through failovers (store/redis_primary.h)
// INVALID_ARGUMENT for a spec of no known form, UNAVAILABLE when the store
// cannot be opened or reached (the message names it).
absl::StatusOr<std::unique_ptr<SessionStore>> OpenSessionStore(
    absl::string_view spec, const SessionStoreOptions& options);

}  // namespace pomcpe

#endif  // POMCPE_STORE_SESSION_STORE_H_
