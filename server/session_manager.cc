// Copyright 2026 The pomcpe Authors.

#include "server/session_manager.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "server/access.h"


#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pomcpe {

SessionManager::SessionManager(SessionLimits limits) : limits_(limits) {
  if (limits_.idle_timeout > absl::ZeroDuration()) {
    expiry_ = std::thread([this] { ExpiryLoop(); });
  }
}

SessionManager::~SessionManager() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  if (expiry_.joinable()) expiry_.join();
}

void SessionManager::ExpiryLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    stop_cv_.wait_for(lock, std::chrono::seconds(1));
    if (stopping_) break;
    lock.unlock();
    ExpireIdle(absl::Now());
    lock.lock();
  }
}

namespace {
absl::Status Full(int max_sessions) {
  return absl::ResourceExhaustedError(absl::StrCat("the server holds its maximum of ",
                                                   max_sessions,
                                                   " sessions (--max_sessions); delete one first"));
}
}  // namespace

absl::Status SessionManager::CheckCapacity() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (static_cast<int>(sessions_.size()) >= limits_.max_sessions) return Full(limits_.max_sessions);
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<Session>> SessionManager::Add(
    std::string domain, std::string params, std::shared_ptr<const Model> model,
    std::unique_ptr<Planner> planner) {
  auto session = std::make_shared<Session>();
  session->id = NewSecret();
  session->token = NewSecret();
  session->domain = std::move(domain);
  session->params = std::move(params);
  session->model = std::move(model);
  session->planner = std::move(planner);
  session->last_used = absl::Now();
  std::lock_guard<std::mutex> lock(mu_);
  if (static_cast<int>(sessions_.size()) >= limits_.max_sessions) return Full(limits_.max_sessions);
  sessions_.emplace(session->id, session);
  return session;
}

absl::StatusOr<std::shared_ptr<Session>> SessionManager::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) {
    return absl::NotFoundError(absl::StrCat("no session '", id, "'"));
  }
  return it->second;
}

absl::Status SessionManager::Remove(const std::string& id) {
  std::shared_ptr<Session> removed;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = sessions_.find(id);
    if (it == sessions_.end()) return absl::NotFoundError(absl::StrCat("no session '", id, "'"));
    removed = std::move(it->second);
    sessions_.erase(it);
  }
  // The tree is freed here, outside the lock (unless a call still holds the
  // session; then when that call ends). glibc keeps freed heap memory for
  // reuse rather than giving it back, and a tree can be hundreds of MB:
  // trimming makes a deleted session's memory leave the server's RSS, which
  // is what operators watch (scripts/soak measures it).
  removed.reset();
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
  return absl::OkStatus();
}

std::vector<std::shared_ptr<Session>> SessionManager::List() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::shared_ptr<Session>> out;
  out.reserve(sessions_.size());
  for (const auto& [id, session] : sessions_) out.push_back(session);
  return out;
}

size_t SessionManager::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return sessions_.size();
}

int SessionManager::ExpireIdle(absl::Time now) {
  if (limits_.idle_timeout <= absl::ZeroDuration()) return 0;
  std::vector<std::string> idle;
  for (const std::shared_ptr<Session>& s : List()) {
    // A session busy in a call holds its lock: it is not idle.
    std::unique_lock<std::mutex> lock(s->mu, std::try_to_lock);
    if (lock.owns_lock() && now - s->last_used > limits_.idle_timeout) idle.push_back(s->id);
  }
  int removed = 0;
  for (const std::string& id : idle) removed += Remove(id).ok();
  return removed;
}

}  // namespace pomcpe
