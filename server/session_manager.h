// Copyright 2026 The pomcpe Authors.
//
// The server's sessions: one model and one planner each, looked up by an
// unguessable id. The manager's lock guards only the id map; every session
// has its own lock, so a long Plan on one session never waits for another.

#ifndef POMCPE_SERVER_SESSION_MANAGER_H_
#define POMCPE_SERVER_SESSION_MANAGER_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "domains/model.h"
#include "planner/planner.h"

namespace pomcpe {

struct Session {
  std::string id;
  std::string token;  // the caller's proof of ownership (server/access.h)
  std::string domain;
  std::string params;
  std::shared_ptr<const Model> model;

  // Guards everything below. Held for the whole of a call on the session.
  std::mutex mu;
  std::unique_ptr<Planner> planner;
  int steps = 0;
  absl::Time last_used;
};

struct SessionLimits {
  int max_sessions = 1000;
  absl::Duration idle_timeout = absl::Minutes(30);  // zero: never expire
  // How often at most the heap is trimmed after sessions are deleted (see
  // SessionManager::Remove); a trim waits a tenth of this after the first
  // deletion it covers, so a burst of deletions costs one.
  absl::Duration trim_interval = absl::Seconds(1);
};

class SessionManager {
 public:
  explicit SessionManager(SessionLimits limits);
  ~SessionManager();  // stops the manager's thread

  SessionManager(const SessionManager&) = delete;
  SessionManager& operator=(const SessionManager&) = delete;

  // RESOURCE_EXHAUSTED when max_sessions sessions exist (a hint for callers
  // that want to refuse before building a planner; Add checks again).
  absl::Status CheckCapacity() const;

  // Adds a session around `planner`; RESOURCE_EXHAUSTED at max_sessions.
  absl::StatusOr<std::shared_ptr<Session>> Add(std::string domain, std::string params,
                                               std::shared_ptr<const Model> model,
                                               std::unique_ptr<Planner> planner);
  // NOT_FOUND for an unknown id. The session stays valid while the caller
  // holds it, even if it is deleted meanwhile.
  absl::StatusOr<std::shared_ptr<Session>> Find(const std::string& id) const;
  // Removes the session; its tree is freed once no call holds it. The freed
  // memory goes back to the system soon after, not in this call: trimming
  // glibc's heap (malloc_trim) took 1-61 ms here (median 6 ms with 32 busy
  // sessions) and stalls every thread allocating meanwhile, so the manager's
  // own thread does it, at most once per `trim_interval`.
  absl::Status Remove(const std::string& id);
  std::vector<std::shared_ptr<Session>> List() const;
  size_t size() const;

  // Removes sessions idle for longer than the timeout; returns how many.
  // Called every second by the manager's own thread, and by tests.
  int ExpireIdle(absl::Time now);

  // How many times the heap has been trimmed (for tests and diagnostics).
  int64_t memory_trims() const { return memory_trims_.load(std::memory_order_relaxed); }

 private:
  // The manager's thread: expires idle sessions every second and trims the
  // heap when Remove asked for it.
  void HousekeepingLoop();

  const SessionLimits limits_;
  mutable std::mutex mu_;
  absl::flat_hash_map<std::string, std::shared_ptr<Session>> sessions_;
  std::condition_variable housekeeping_cv_;
  bool stopping_ = false;
  bool trim_pending_ = false;                          // guarded by mu_
  std::chrono::steady_clock::time_point trim_after_;  // guarded by mu_
  std::atomic<int64_t> memory_trims_{0};
  std::thread housekeeping_;
};


}  // namespace pomcpe

#endif  // POMCPE_SERVER_SESSION_MANAGER_H_
