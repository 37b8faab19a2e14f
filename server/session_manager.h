// Copyright 2026 The pomcpe Authors.
//
// The server's sessions: one model and one planner each, looked up by an
// unguessable id. The manager's lock guards only the id map; every session
// has its own lock, so a long Plan on one session never waits for another.

#ifndef POMCPE_SERVER_SESSION_MANAGER_H_
#define POMCPE_SERVER_SESSION_MANAGER_H_

#include <condition_variable>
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
};

class SessionManager {
 public:
  explicit SessionManager(SessionLimits limits);
  ~SessionManager();  // stops the expiry thread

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
  absl::Status Remove(const std::string& id);
  std::vector<std::shared_ptr<Session>> List() const;
  size_t size() const;

  // Removes sessions idle for longer than the timeout; returns how many.
  // Called every second by the manager's own thread, and by tests.
  int ExpireIdle(absl::Time now);

 private:
  void ExpiryLoop();

  const SessionLimits limits_;
  mutable std::mutex mu_;
  absl::flat_hash_map<std::string, std::shared_ptr<Session>> sessions_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::thread expiry_;
};


}  // namespace pomcpe

#endif  // POMCPE_SERVER_SESSION_MANAGER_H_
