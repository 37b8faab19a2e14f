// Copyright 2026 The pomcpe Authors.
//
// The threads of one call whose work may throw (it calls a model: user
// code). An exception that leaves a thread's function ends the process;
// WorkerThreads catches it on the thread, raises the call's stop flag so
// that the other threads end their work soon, and Join rethrows the first
// one on the caller's thread, whose boundary turns it into a status
// (port/model_fault.h).
//
// If the caller's own share of the work throws instead, the destructor
// raises the flag and joins every thread before the exception goes on: no
// thread outlives the call, and none is left joinable (which would end the
// process too).

#ifndef POMCPE_PORT_WORKER_THREADS_H_
#define POMCPE_PORT_WORKER_THREADS_H_

#include <atomic>
#include <exception>
#include <functional>
#include <thread>
#include <utility>
#include <vector>

#include "port/mutex.h"

namespace pomcpe {

class WorkerThreads {
 public:
  // `stop` (may be null) is raised when a thread throws and when the
  // caller's part throws; the work is expected to watch it.
  explicit WorkerThreads(std::atomic<bool>* stop = nullptr) : stop_(stop) {}
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;

  ~WorkerThreads() {
    if (threads_.empty()) return;
    Raise();
    for (std::thread& t : threads_) t.join();
  }

  // Runs `work` on a new thread. Throws std::system_error, as std::thread
  // does, when no thread can be made.
  void Start(std::function<void()> work) {
    threads_.emplace_back([this, work = std::move(work)] {
      try {
        work();
      } catch (...) {
        {
          MutexLock lock(&mu_);
          if (first_ == nullptr) first_ = std::current_exception();
        }
        Raise();
      }
    });
  }

  // Joins every thread, then rethrows the first exception one of them threw.
  void Join() {
    for (std::thread& t : threads_) t.join();
    threads_.clear();
    std::exception_ptr first;
    {
      MutexLock lock(&mu_);
      first = std::exchange(first_, nullptr);
    }
    if (first != nullptr) std::rethrow_exception(first);
  }

 private:
  void Raise() {
    if (stop_ != nullptr) stop_->store(true, std::memory_order_relaxed);
  }

  std::atomic<bool>* const stop_;
  std::vector<std::thread> threads_;  // the caller's thread only
  Mutex mu_;
  std::exception_ptr first_ ABSL_GUARDED_BY(mu_);
};

}  // namespace pomcpe

#endif  // POMCPE_PORT_WORKER_THREADS_H_
