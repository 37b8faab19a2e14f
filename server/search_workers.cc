// Copyright 2026 The pomcpe Authors.

#include "server/search_workers.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <utility>

namespace pomcpe {

SearchWorkers::SearchWorkers(absl::Duration idle_exit) : idle_exit_(idle_exit) {}

SearchWorkers::~SearchWorkers() {
  std::vector<std::thread> threads;
  {
    MutexLock lock(&mu_);
    stopping_ = true;
    for (Worker* w : parked_) w->wake.Signal();
    while (live_ != 0) all_exited_.Wait(&mu_);
    threads.swap(threads_);
  }
  for (std::thread& t : threads) t.join();
}

void SearchWorkers::Run(const std::function<void()>& work) {
  // The caller's own completion flag and condition: a worker is parked, and
  // may be handed more work, before its caller has seen it finish.
  bool done = false;
  std::exception_ptr thrown;
  CondVar finished;
  {
    mu_.Lock();
    Worker* w;
    if (!parked_.empty()) {
      w = parked_.back();  // the warmest: its stack and caches were used last
      parked_.pop_back();
    } else {
      auto fresh = std::make_unique<Worker>();
      try {
        threads_.emplace_back(&SearchWorkers::Loop, this, fresh.get());
      } catch (const std::exception&) {
        // No thread to be had (RLIMIT_NPROC, memory): the search still
        // runs, here, at the caller's priority.
        mu_.Unlock();
        work();
        return;
      }
      w = fresh.release();  // owned by its thread now, which deletes it when it ends
      ++live_;
    }
    w->work = &work;
    w->done = &done;
    w->thrown = &thrown;
    w->finished = &finished;
    w->wake.Signal();
    while (!done) finished.Wait(&mu_);
    mu_.Unlock();
  }
  JoinExited();
  if (thrown != nullptr) std::rethrow_exception(thrown);
}

void SearchWorkers::Loop(Worker* worker) {
  std::unique_ptr<Worker> own(worker);
  // Named, so that `top -H` and perf tell searches from gRPC's threads.
  pthread_setname_np(pthread_self(), "pomcpe-search");
  sched_param param{};
  const int refused = pthread_setschedparam(pthread_self(), SCHED_IDLE, &param);
  if (refused != 0) {
    // A seccomp profile may forbid it; the searches still run, only without
    // the promptness the background class gives the RPC threads. Say so once.
    static std::once_flag said;
    std::call_once(said, [refused] {
      std::fprintf(stderr,
                   "pomcpe-server: SCHED_IDLE refused for search threads (%s); searches run at "
                   "normal priority\n",
                   std::strerror(refused));
    });
  }
  mu_.Lock();
  if (refused != 0) background_ = false;
  while (true) {
    const auto idle_until =
        std::chrono::steady_clock::now() + absl::ToChronoNanoseconds(idle_exit_);
    bool in_time = true;
    while (worker->work == nullptr && !stopping_ && in_time) {
      in_time = worker->wake.WaitUntil(&mu_, idle_until);
    }
    if (worker->work == nullptr) {
      // Idle too long, or the pool is ending: leave the parked list.
      parked_.erase(std::remove(parked_.begin(), parked_.end(), worker), parked_.end());
      break;
    }
    const std::function<void()>* work = worker->work;
    mu_.Unlock();
    std::exception_ptr thrown;
    try {
      (*work)();
    } catch (...) {
      thrown = std::current_exception();
    }
    mu_.Lock();
    worker->work = nullptr;
    *worker->thrown = thrown;
    *worker->done = true;
    worker->finished->Signal();
    worker->done = nullptr;
    worker->thrown = nullptr;
    worker->finished = nullptr;
    parked_.push_back(worker);
  }
  --live_;
  exited_.push_back(std::this_thread::get_id());
  all_exited_.SignalAll();
  mu_.Unlock();
}

void SearchWorkers::JoinExited() {
  std::vector<std::thread> ended;
  {
    MutexLock lock(&mu_);
    if (exited_.empty()) return;
    for (const std::thread::id id : exited_) {
      auto it = std::find_if(threads_.begin(), threads_.end(),
                             [id](const std::thread& t) { return t.get_id() == id; });
      if (it == threads_.end()) continue;
      ended.push_back(std::move(*it));
      threads_.erase(it);
    }
    exited_.clear();
  }
  for (std::thread& t : ended) t.join();
}

int SearchWorkers::live() const {
  MutexLock lock(&mu_);
  return live_;
}

bool SearchWorkers::background() const {
  MutexLock lock(&mu_);
  return background_;
}

}  // namespace pomcpe
