// Copyright 2026 The pomcpe Authors.

#include "server/search_workers.h"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/time/clock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

int PolicyOfThisThread() {
  int policy = -1;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  return policy;
}

TEST(SearchWorkers, RunsTheWorkAtIdlePriorityElsewhereAndReturnsWhenItIsDone) {
  SearchWorkers workers;
  int policy = -1;
  std::thread::id ran_on;
  bool finished = false;
  workers.Run([&] {
    policy = PolicyOfThisThread();
    ran_on = std::this_thread::get_id();
    absl::SleepFor(absl::Milliseconds(20));
    finished = true;
  });
  EXPECT_TRUE(finished);
  EXPECT_EQ(policy, SCHED_IDLE);
  EXPECT_TRUE(workers.background());
  EXPECT_NE(ran_on, std::this_thread::get_id());
  EXPECT_EQ(PolicyOfThisThread(), SCHED_OTHER) << "the caller's priority must not change";
}

TEST(SearchWorkers, ThreadsTheWorkStartsInheritTheBackgroundPriority) {
  // Root-parallel search starts its helper threads inside Plan.
  SearchWorkers workers;
  int helper_policy = -1;
  workers.Run([&] {
    std::thread helper([&] { helper_policy = PolicyOfThisThread(); });
    helper.join();
  });
  EXPECT_EQ(helper_policy, SCHED_IDLE);
}

TEST(SearchWorkers, ReusesAParkedWorker) {
  SearchWorkers workers;
  std::thread::id first, second;
  workers.Run([&] { first = std::this_thread::get_id(); });
  workers.Run([&] { second = std::this_thread::get_id(); });
  EXPECT_EQ(first, second);
  EXPECT_EQ(workers.live(), 1);
}

TEST(SearchWorkers, ConcurrentCallsEachGetAWorker) {
  // Each work waits (bounded) until all four are running: on fewer than
  // four workers they could not all be.
  constexpr int kCallers = 4;
  SearchWorkers workers;
  std::mutex mu;
  std::condition_variable arrived;
  int running = 0;
  std::atomic<int> met{0};
  std::vector<std::thread> callers;
  for (int i = 0; i < kCallers; ++i) {
    callers.emplace_back([&] {
      workers.Run([&] {
        std::unique_lock<std::mutex> lock(mu);
        ++running;
        arrived.notify_all();
        if (arrived.wait_for(lock, std::chrono::seconds(5),
                             [&] { return running == kCallers; })) {
          met.fetch_add(1);
        }
      });
    });
  }
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(met.load(), kCallers);
  EXPECT_EQ(workers.live(), kCallers);
}

TEST(SearchWorkers, IdleWorkersEndAndNewOnesAreMadeWhenNeeded) {
  SearchWorkers workers(absl::Milliseconds(20));
  int runs = 0;
  workers.Run([&] { ++runs; });
  EXPECT_EQ(workers.live(), 1);
  const absl::Time give_up = absl::Now() + absl::Seconds(5);
  while (workers.live() > 0 && absl::Now() < give_up) absl::SleepFor(absl::Milliseconds(5));
  EXPECT_EQ(workers.live(), 0);
  workers.Run([&] { ++runs; });
  EXPECT_EQ(runs, 2);
}

}  // namespace
}  // namespace pomcpe
