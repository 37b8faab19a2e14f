// Copyright 2026 The pomcpe Authors.
//
// A mutex for fields marked ABSL_GUARDED_BY, and a condition variable to
// wait on with it, as LevelDB's port::Mutex and port::CondVar, carrying
// Clang's thread-safety attributes so that `-Wthread-safety` (a Clang
// build's -Werror=thread-safety, CMakeLists.txt) checks who touches what.
// Every lock in the project is this one. Built on std::mutex and
// std::condition_variable, which
// ThreadSanitizer sees through libstdc++ (it does not see the uninstrumented
// Abseil that Debian ships), and which give LockUntil: a caller that must
// answer by a deadline waits for the lock only until then, which
// std::timed_mutex would give through pthread_mutex_clocklock, a call
// Debian 12's ThreadSanitizer does not intercept.

#ifndef POMCPE_PORT_MUTEX_H_
#define POMCPE_PORT_MUTEX_H_

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "absl/base/thread_annotations.h"
#include "absl/functional/function_ref.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace pomcpe {

class ABSL_LOCKABLE Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ABSL_EXCLUSIVE_LOCK_FUNCTION() {
    std::unique_lock<std::mutex> lock(mu_);
    free_.wait(lock, [this] { return !held_; });
    held_ = true;
  }
  void Unlock() ABSL_UNLOCK_FUNCTION() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      held_ = false;
    }
    free_.notify_one();
  }
  bool TryLock() ABSL_EXCLUSIVE_TRYLOCK_FUNCTION(true) {
    std::lock_guard<std::mutex> lock(mu_);
    if (held_) return false;
    held_ = true;
    return true;
  }
  // Waits for the lock until `deadline`, or until `give_up()` returns true
  // (asked every `poll` while waiting); true when the lock was taken.
  bool LockUntil(absl::Time deadline, absl::FunctionRef<bool()> give_up,
                 absl::Duration poll = absl::Milliseconds(20))
      ABSL_EXCLUSIVE_TRYLOCK_FUNCTION(true) {
    std::unique_lock<std::mutex> lock(mu_);
    while (held_) {
      const absl::Time now = absl::Now();
      if (now >= deadline || give_up()) return false;
      free_.wait_until(lock, absl::ToChronoTime(std::min(deadline, now + poll)));
    }
    held_ = true;
    return true;
  }
  void AssertHeld() const ABSL_ASSERT_EXCLUSIVE_LOCK() {}

 private:
  friend class CondVar;
  std::mutex mu_;                   // guards held_
  std::condition_variable free_;    // held_ became false
  bool held_ = false;
};

// Waiting for a condition on fields a Mutex guards, as absl::CondVar: the
// waiter holds the mutex, checks the condition, and waits in a loop (a wait
// may also return spuriously), `while (!ready_) cv.Wait(&mu_);`; whoever
// makes the condition true holds the mutex when it does, and signals (with
// or without it). The loop, not a predicate lambda: the thread-safety
// analysis checks the condition's reads where they are written. One
// condition variable waits with one mutex at a time.
class CondVar {
 public:
  CondVar() = default;
  CondVar(const CondVar&) = delete;
  CondVar& operator=(const CondVar&) = delete;

  // Releases `mu`, waits for a Signal, takes `mu` again.
  void Wait(Mutex* mu) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu) {
    std::unique_lock<std::mutex> lock(Release(mu));
    cv_.wait(lock);
    Reacquire(mu, lock);
  }
  // As Wait, until `deadline` at most; false when it passed.
  template <typename Clock, typename Duration>
  bool WaitUntil(Mutex* mu, std::chrono::time_point<Clock, Duration> deadline)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu) {
    std::unique_lock<std::mutex> lock(Release(mu));
    const bool signalled = cv_.wait_until(lock, deadline) == std::cv_status::no_timeout;
    Reacquire(mu, lock);
    return signalled;
  }
  bool WaitUntil(Mutex* mu, absl::Time deadline) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu) {
    if (deadline == absl::InfiniteFuture()) {
      Wait(mu);
      return true;
    }
    return WaitUntil(mu, absl::ToChronoTime(deadline));
  }
  void Signal() { cv_.notify_one(); }
  void SignalAll() { cv_.notify_all(); }

 private:
  // The waiter gives the mutex up and starts waiting under the mutex's own
  // lock, so that a signaller, who must take the mutex (and so that lock)
  // to change the condition, cannot signal in between and be missed.
  static std::unique_lock<std::mutex> Release(Mutex* mu) {
    std::unique_lock<std::mutex> lock(mu->mu_);
    mu->held_ = false;
    mu->free_.notify_one();
    return lock;
  }
  static void Reacquire(Mutex* mu, std::unique_lock<std::mutex>& lock) {
    while (mu->held_) mu->free_.wait(lock);
    mu->held_ = true;
  }

  std::condition_variable cv_;
};

class ABSL_SCOPED_LOCKABLE MutexLock {
 public:
  explicit MutexLock(Mutex* mu) ABSL_EXCLUSIVE_LOCK_FUNCTION(mu) : mu_(mu) { mu_->Lock(); }
  // Takes over a lock the caller holds (from TryLock or LockUntil).
  MutexLock(Mutex* mu, std::adopt_lock_t) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu) : mu_(mu) {}
  ~MutexLock() ABSL_UNLOCK_FUNCTION() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

}  // namespace pomcpe

#endif  // POMCPE_PORT_MUTEX_H_
