// Copyright 2026 The pomcpe Authors.
//
// Built by tests/thread_safety/CMakeLists.txt only: with
// POMCPE_READ_UNDER_LOCK it is correct; without, it reads a guarded field
// without the lock, which the project's Clang flags must refuse.

#include "absl/base/thread_annotations.h"
#include "port/mutex.h"

namespace pomcpe {

class Counter {
 public:
  int Read() {
#ifdef POMCPE_READ_UNDER_LOCK
    MutexLock lock(&mu_);
#endif
    return value_;
  }

 private:
  Mutex mu_;
  int value_ ABSL_GUARDED_BY(mu_) = 0;
};

int ReadOnce() {
  Counter counter;
  return counter.Read();
}

}  // namespace pomcpe
