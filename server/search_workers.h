// Copyright 2026 The pomcpe Authors.
//
// Threads that run searches at background CPU priority (SCHED_IDLE), so
// that the server's RPC threads, and clients on the same machine, take a
// core from a search the moment they wake instead of waiting for the
// kernel's next preemption point. Why: with every core searching, the
// request of a Plan and the answer of another wait for a core, and under
// many sessions that wait is most of a Plan's overshoot
// (docs/decisions/0004-deadline-experiments.md). A search loses little by it
// where the cores are the server's own (a dedicated host, a container's
// cgroup): the other work is short. Beside other busy processes it gets no
// CPU at all and misses its deadline by far, so the server uses these
// threads only when asked (ServiceLimits::background_searches).
//
// A thread that has lowered its priority cannot raise it again without
// CAP_SYS_NICE (or RLIMIT_NICE >= 20), which a container's user does not
// have, so searches do not lower the RPC thread's priority: they run on
// these threads, which keep it lowered for life.
//
// Thread safety: every method may be called from any thread.

#ifndef POMCPE_SERVER_SEARCH_WORKERS_H_
#define POMCPE_SERVER_SEARCH_WORKERS_H_

#include <exception>
#include <functional>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/time/time.h"
#include "port/mutex.h"

namespace pomcpe {

class SearchWorkers {
 public:
  // A worker with nothing to do for `idle_exit` ends (it is made again when
  // needed), so a burst of concurrent searches does not leave its threads.
  explicit SearchWorkers(absl::Duration idle_exit = absl::Seconds(10));
  // Waits for the work under way and ends every worker.
  ~SearchWorkers();

  SearchWorkers(const SearchWorkers&) = delete;
  SearchWorkers& operator=(const SearchWorkers&) = delete;

  // Runs `work` on a worker (a parked one, or a new one when all are busy)
  // and returns when it has returned. Threads that `work` starts inherit the
  // background priority. When no thread can be made, runs `work` on the
  // calling thread. What `work` throws is rethrown here, on the caller's
  // thread (an exception leaving a worker's thread would end the process).
  void Run(const std::function<void()>& work);

  // Workers alive, busy or parked.
  int live() const;
  // False when the kernel refused SCHED_IDLE to a worker (it then ran at the
  // priority it was made with).
  bool background() const;

 private:
  // A worker's hand-off: the work, and its caller's flag and condition to
  // set when it is done. Each field is guarded by the pool's mu_, which an
  // annotation in a nested struct cannot name: only the pool's functions
  // that hold mu_ touch them (Run, Loop).
  struct Worker {
    const std::function<void()>* work = nullptr;
    bool* done = nullptr;
    std::exception_ptr* thrown = nullptr;  // what the work threw
    CondVar* finished = nullptr;
    CondVar wake;  // work came, or the pool is ending
  };
  void Loop(Worker* worker);
  void JoinExited() ABSL_LOCKS_EXCLUDED(mu_);

  const absl::Duration idle_exit_;
  mutable Mutex mu_;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  bool background_ ABSL_GUARDED_BY(mu_) = true;
  int live_ ABSL_GUARDED_BY(mu_) = 0;
  std::vector<Worker*> parked_ ABSL_GUARDED_BY(mu_);  // most recently parked last
  std::vector<std::thread> threads_ ABSL_GUARDED_BY(mu_);  // workers not yet joined
  std::vector<std::thread::id> exited_ ABSL_GUARDED_BY(mu_);  // ended, to be joined
  CondVar all_exited_;
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_SEARCH_WORKERS_H_
