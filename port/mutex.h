// Copyright 2026 The pomcpe Authors.
//
// A mutex for fields marked ABSL_GUARDED_BY, as LevelDB's port::Mutex: a
// thin wrapper around std::mutex carrying Clang's thread-safety attributes,
// so that `-Wthread-safety` checks who touches what, and ThreadSanitizer,
// which sees std::mutex through libstdc++ but not the uninstrumented
// Abseil that Debian ships, still sees every lock.

#ifndef POMCPE_PORT_MUTEX_H_
#define POMCPE_PORT_MUTEX_H_

#include <mutex>

#include "absl/base/thread_annotations.h"

namespace pomcpe {

class ABSL_LOCKABLE Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ABSL_EXCLUSIVE_LOCK_FUNCTION() { mu_.lock(); }
  void Unlock() ABSL_UNLOCK_FUNCTION() { mu_.unlock(); }
  bool TryLock() ABSL_EXCLUSIVE_TRYLOCK_FUNCTION(true) { return mu_.try_lock(); }
  void AssertHeld() const ABSL_ASSERT_EXCLUSIVE_LOCK() {}

 private:
  std::mutex mu_;
};

class ABSL_SCOPED_LOCKABLE MutexLock {
 public:
  explicit MutexLock(Mutex* mu) ABSL_EXCLUSIVE_LOCK_FUNCTION(mu) : mu_(mu) { mu_->Lock(); }
  ~MutexLock() ABSL_UNLOCK_FUNCTION() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

}  // namespace pomcpe

#endif  // POMCPE_PORT_MUTEX_H_
