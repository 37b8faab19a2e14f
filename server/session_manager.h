// Copyright 2026 The pomcpe Authors.
//
// The server's sessions: one model and one planner each, looked up by an
// unguessable id. The manager's lock guards only the id map; every session
// has its own lock, so a long Plan on one session never waits for another.

#ifndef POMCPE_SERVER_SESSION_MANAGER_H_
#define POMCPE_SERVER_SESSION_MANAGER_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "pomcpe/model.h"
#include "planner/planner.h"
#include "port/mutex.h"
#include "server/session_record.h"

namespace pomcpe {

// One session: its model and planner, and what a store keeps of it.
struct Session {
  Session(std::string id, std::string token_sha256, std::string domain, std::string params,
          std::shared_ptr<const Model> model)
      : id(std::move(id)), token_sha256(std::move(token_sha256)), domain(std::move(domain)),
        params(std::move(params)), model(std::move(model)) {}

  const std::string id;
  // SHA-256 of the caller's proof of ownership (server/access.h): neither
  // memory nor a store holds the token itself.
  const std::string token_sha256;
  const std::string domain;
  const std::string params;
  const std::shared_ptr<const Model> model;
  // Set when the session leaves the server (DeleteSession, the idle
  // timeout): a search running on it stops at its next check.
  std::atomic<bool> deleted{false};
  // The tree's size after the last call that changed it, for the metrics
  // (read without the lock, which a search holds).
  std::atomic<int64_t> nodes{0};

  // Held for the whole of a call on the session.
  Mutex mu;
  std::unique_ptr<Planner> planner ABSL_GUARDED_BY(mu);
  int steps ABSL_GUARDED_BY(mu) = 0;
  History history ABSL_GUARDED_BY(mu);  // every real step, in order
  // The store's version of the state this copy holds (store/session_store.h).
  int64_t version ABSL_GUARDED_BY(mu) = 0;
  absl::Time last_used ABSL_GUARDED_BY(mu);
  // When the store last heard of this session's use (CreateSession,
  // Advance, or a Touch on a Plan), so that it does not expire it.
  absl::Time store_touched ABSL_GUARDED_BY(mu);
};

struct SessionLimits {
  int max_sessions = 1000;
  absl::Duration idle_timeout = absl::Minutes(30);  // zero: never expire
  // How often at most the heap is trimmed after sessions are deleted (see
  // SessionManager::Remove); a trim waits a tenth of this after the first
  // deletion it covers, so a burst of deletions costs one.
  absl::Duration trim_interval = absl::Seconds(1);
  // Run by the manager's thread about once a second (the session store's
  // own expiry); may be empty.
  std::function<void()> housekeeping;
};

class SessionManager {
 public:
  explicit SessionManager(SessionLimits limits);
  ~SessionManager();  // stops the manager's thread

  SessionManager(const SessionManager&) = delete;
  SessionManager& operator=(const SessionManager&) = delete;

  // RESOURCE_EXHAUSTED when max_sessions sessions exist (a hint for callers
  // that hold every session in memory and want to refuse before building a
  // planner; Add checks again).
  absl::Status CheckCapacity() const;

  // Holds `session`, or the session of the same id already held (a restore
  // that raced another): returns the one held. At max_sessions, with
  // `make_room` (for sessions that a store keeps: the one removed is loaded
  // again on its next call), first removes the least recently used session
  // that no call holds, in the same hold of the manager's lock as the
  // insertion, so that concurrent Adds cannot take each other's room;
  // RESOURCE_EXHAUSTED when every session is in a call, or without
  // `make_room`.
  absl::StatusOr<std::shared_ptr<Session>> Add(std::shared_ptr<Session> session,
                                               bool make_room = false);

  // NOT_FOUND for an unknown id. The session stays valid while the caller
  // holds it, even if it is deleted meanwhile.
  absl::StatusOr<std::shared_ptr<Session>> Find(const std::string& id) const;
  // Removes the session from memory (a store keeps its record); its tree is
  // freed once no call holds it. The freed
  // memory goes back to the system soon after, not in this call: trimming
  // glibc's heap (malloc_trim) can take milliseconds and stalls every thread
  // allocating meanwhile (docs/decisions/0004-deadline-experiments.md), so
  // the manager's own thread does it, at most once per `trim_interval`.
  // A search running on it stops (Session::deleted).
  absl::Status Remove(const std::string& id);
  // Removes it from memory only (a store keeps it): calls that hold it go on.
  absl::Status Evict(const std::string& id);
  std::vector<std::shared_ptr<Session>> List() const;
  size_t size() const;

  // Removes sessions idle for longer than the timeout from memory; returns
  // how many.
  // Called every second by the manager's own thread, and by tests.
  int ExpireIdle(absl::Time now);

  // How many times the heap has been trimmed (for tests and diagnostics).
  int64_t memory_trims() const { return memory_trims_.load(std::memory_order_relaxed); }

 private:
  absl::Status Drop(const std::string& id, bool deleted);
  // Asks the manager's thread to trim the heap soon: a session left memory.
  void ScheduleTrim() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The manager's thread: expires idle sessions every second and trims the
  // heap when Remove asked for it.
  void HousekeepingLoop();

  const SessionLimits limits_;
  mutable Mutex mu_;
  absl::flat_hash_map<std::string, std::shared_ptr<Session>> sessions_ ABSL_GUARDED_BY(mu_);
  CondVar housekeeping_cv_;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  bool trim_pending_ ABSL_GUARDED_BY(mu_) = false;
  std::chrono::steady_clock::time_point trim_after_ ABSL_GUARDED_BY(mu_);
  std::atomic<int64_t> memory_trims_{0};
  std::thread housekeeping_;
};


}  // namespace pomcpe

#endif  // POMCPE_SERVER_SESSION_MANAGER_H_
