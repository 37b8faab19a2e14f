// Copyright 2026 The pomcpe Authors.

#include "server/session_manager.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "port/heap.h"
#include "port/quote.h"

namespace pomcpe {

SessionManager::SessionManager(SessionLimits limits) : limits_(limits) {
  housekeeping_ = std::thread([this] { HousekeepingLoop(); });
}

SessionManager::~SessionManager() {
  {
    MutexLock lock(&mu_);
    stopping_ = true;
  }
  housekeeping_cv_.SignalAll();
  housekeeping_.join();
}

void SessionManager::HousekeepingLoop() {
  using Clock = std::chrono::steady_clock;
  const auto interval = absl::ToChronoNanoseconds(limits_.trim_interval);
  Clock::time_point next_expiry = Clock::now() + std::chrono::seconds(1);
  Clock::time_point next_trim_allowed = Clock::now();
  mu_.Lock();
  while (!stopping_) {
    Clock::time_point wake = next_expiry;
    if (trim_pending_) wake = std::min(wake, std::max(trim_after_, next_trim_allowed));
    housekeeping_cv_.WaitUntil(&mu_, wake);
    if (stopping_) break;
    const Clock::time_point now = Clock::now();
    const bool trim = trim_pending_ && now >= trim_after_ && now >= next_trim_allowed;
    if (trim) trim_pending_ = false;
    mu_.Unlock();
    if (now >= next_expiry) {
      ExpireIdle(absl::Now());
      if (limits_.housekeeping) limits_.housekeeping();
      next_expiry = now + std::chrono::seconds(1);
    }
    if (trim) {
      // A tree can be hundreds of MB: this makes a deleted session's memory
      // leave the server's RSS (scripts/soak measures it).
      ReleaseFreeHeapMemory();
      memory_trims_.fetch_add(1, std::memory_order_relaxed);
      next_trim_allowed = Clock::now() + interval;
    }
    mu_.Lock();
  }
  mu_.Unlock();
}

namespace {
absl::Status Full(int max_sessions) {
  return absl::ResourceExhaustedError(absl::StrCat("the server holds its maximum of ",
                                                   max_sessions,
                                                   " sessions (--max_sessions); delete one first"));
}
}  // namespace

absl::Status SessionManager::CheckCapacity() const {
  MutexLock lock(&mu_);
  if (static_cast<int>(sessions_.size()) >= limits_.max_sessions) return Full(limits_.max_sessions);
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<Session>> SessionManager::Add(std::shared_ptr<Session> session,
                                                             bool make_room) {
  // Freed after the lock is released: a tree can take milliseconds to free.
  std::shared_ptr<Session> evicted;
  MutexLock lock(&mu_);
  if (auto it = sessions_.find(session->id); it != sessions_.end()) return it->second;
  if (static_cast<int>(sessions_.size()) >= limits_.max_sessions) {
    if (!make_room) return Full(limits_.max_sessions);
    auto oldest = sessions_.end();
    absl::Time oldest_use = absl::InfiniteFuture();
    for (auto it = sessions_.begin(); it != sessions_.end(); ++it) {
      // A session in a call holds its lock and stays. TryLock never waits,
      // so taking it under mu_ cannot deadlock with a call that holds it
      // and asks the manager for something.
      Session& s = *it->second;
      if (!s.mu.TryLock()) continue;
      if (s.last_used < oldest_use) {
        oldest_use = s.last_used;
        oldest = it;
      }
      s.mu.Unlock();
    }
    if (oldest == sessions_.end()) return Full(limits_.max_sessions);
    evicted = std::move(oldest->second);
    sessions_.erase(oldest);
    ScheduleTrim();
  }
  sessions_.emplace(session->id, session);
  return session;
}

absl::StatusOr<std::shared_ptr<Session>> SessionManager::Find(const std::string& id) const {
  MutexLock lock(&mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) {
    return absl::NotFoundError(absl::StrCat("no session ", Quote(id)));
  }
  return it->second;
}

absl::Status SessionManager::Remove(const std::string& id) { return Drop(id, /*deleted=*/true); }

absl::Status SessionManager::Evict(const std::string& id) { return Drop(id, /*deleted=*/false); }

void SessionManager::ScheduleTrim() {
  if (!trim_pending_) {
    trim_pending_ = true;
    trim_after_ = std::chrono::steady_clock::now() +
                  absl::ToChronoNanoseconds(limits_.trim_interval / 10);
  }
  housekeeping_cv_.SignalAll();
}

absl::Status SessionManager::Drop(const std::string& id, bool deleted) {
  std::shared_ptr<Session> removed;
  {
    MutexLock lock(&mu_);
    auto it = sessions_.find(id);
    if (it == sessions_.end()) return absl::NotFoundError(absl::StrCat("no session ", Quote(id)));
    removed = std::move(it->second);
    sessions_.erase(it);
    if (deleted) removed->deleted.store(true, std::memory_order_relaxed);
  }
  // The tree is freed here, outside the lock (unless a call still holds the
  // session; then when that call ends), and the heap trimmed later.
  removed.reset();
  MutexLock lock(&mu_);
  ScheduleTrim();
  return absl::OkStatus();
}

std::vector<std::shared_ptr<Session>> SessionManager::List() const {
  MutexLock lock(&mu_);
  std::vector<std::shared_ptr<Session>> out;
  out.reserve(sessions_.size());
  for (const auto& [id, session] : sessions_) out.push_back(session);
  return out;
}

size_t SessionManager::size() const {
  MutexLock lock(&mu_);
  return sessions_.size();
}

int SessionManager::ExpireIdle(absl::Time now) {
  if (limits_.idle_timeout <= absl::ZeroDuration()) return 0;
  std::vector<std::string> idle;
  for (const std::shared_ptr<Session>& s : List()) {
    // A session busy in a call holds its lock: it is not idle.
    if (!s->mu.TryLock()) continue;
    if (now - s->last_used > limits_.idle_timeout) idle.push_back(s->id);
    s->mu.Unlock();
  }
  int removed = 0;
  for (const std::string& id : idle) removed += Remove(id).ok();
  return removed;
}

}  // namespace pomcpe
