// Copyright 2026 The pomcpe Authors.

#include "server/cpu_slots.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace pomcpe {
namespace {

TEST(CpuSlots, NeverMoreHoldersThanSlotsAndEveryoneGetsTurns) {
  CpuSlots slots(2);
  std::atomic<int> holding{0}, most{0};
  std::vector<int> turns(8, 0);
  std::vector<std::thread> threads;
  const absl::Time end = absl::Now() + absl::Milliseconds(200);
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      CpuSlots::Hold hold(&slots, end);
      while (absl::Now() < end) {
        if (hold.held()) {
          const int now = holding.fetch_add(1) + 1;
          int seen = most.load();
          while (now > seen && !most.compare_exchange_weak(seen, now)) {
          }
          ++turns[t];
          absl::SleepFor(absl::Microseconds(200));
          holding.fetch_sub(1);
        }
        hold.Yield();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_LE(most.load(), 2);
  for (int t = 0; t < 8; ++t) EXPECT_GT(turns[t], 3) << "thread " << t << " starved";
}

TEST(CpuSlots, WideHoldersCountEveryCoreTheyUse) {
  // Two holders of two slots (search_threads = 2) among four of one: the
  // cores in use never exceed the slots, and everyone gets turns.
  CpuSlots slots(2);
  std::atomic<int> in_use{0}, most{0};
  std::vector<int> turns(6, 0);
  std::vector<std::thread> threads;
  const absl::Time end = absl::Now() + absl::Milliseconds(300);
  for (int t = 0; t < 6; ++t) {
    const int width = t < 2 ? 2 : 1;
    threads.emplace_back([&, t, width] {
      CpuSlots::Hold hold(&slots, end, /*urgent=*/false, width);
      while (absl::Now() < end) {
        if (hold.held()) {
          const int now = in_use.fetch_add(width) + width;
          int seen = most.load();
          while (now > seen && !most.compare_exchange_weak(seen, now)) {
          }
          ++turns[t];
          absl::SleepFor(absl::Microseconds(200));
          in_use.fetch_sub(width);
        }
        hold.Yield();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_LE(most.load(), 2);
  for (int t = 0; t < 6; ++t) EXPECT_GT(turns[t], 2) << "thread " << t << " starved";
}

TEST(CpuSlots, AWideWaiterKeepsItsPlaceAheadOfNarrowOnes) {
  CpuSlots slots(2);
  ASSERT_TRUE(slots.Acquire(absl::InfiniteFuture()));  // one of two taken
  std::mutex mu;
  std::vector<int> order;
  std::thread wide([&] {
    ASSERT_TRUE(slots.Acquire(absl::InfiniteFuture(), /*urgent=*/false, 2));
    {
      std::lock_guard<std::mutex> lock(mu);
      order.push_back(2);
    }
    slots.Release(2);
  });
  while (slots.waiting() < 1) std::this_thread::yield();
  // One slot is free, but the wide waiter is first in line: a narrow caller
  // queues behind it instead of taking the slot it is waiting to complete.
  std::thread narrow([&] {
    ASSERT_TRUE(slots.Acquire(absl::InfiniteFuture()));
    {
      std::lock_guard<std::mutex> lock(mu);
      order.push_back(1);
    }
    slots.Release();
  });
  // Bounded: if the narrow caller took the free slot it never waits, and
  // the order below says so instead of the test hanging.
  for (const absl::Time give_up = absl::Now() + absl::Seconds(2);
       slots.waiting() < 2 && absl::Now() < give_up;) {
    std::this_thread::yield();
  }
  slots.Release();
  wide.join();
  narrow.join();
  EXPECT_EQ(order, (std::vector<int>{2, 1}));
  // A count above the slots takes them all, and gives them all back.
  ASSERT_TRUE(slots.Acquire(absl::Now(), /*urgent=*/false, 5));
  EXPECT_FALSE(slots.Acquire(absl::Now()));
  slots.Release(5);
  EXPECT_TRUE(slots.Acquire(absl::Now(), /*urgent=*/false, 2));
  slots.Release(2);
}

TEST(CpuSlots, AcquireGivesUpAtTheDeadline) {
  CpuSlots slots(1);
  ASSERT_TRUE(slots.Acquire(absl::InfiniteFuture()));
  const absl::Time start = absl::Now();
  EXPECT_FALSE(slots.Acquire(start + absl::Milliseconds(30)));
  EXPECT_GE(absl::Now() - start, absl::Milliseconds(29));
  EXPECT_FALSE(slots.contended());  // the waiter left the queue
  slots.Release();
  EXPECT_TRUE(slots.Acquire(absl::Now()));
  slots.Release();
}

TEST(CpuSlots, YieldHandsTheSlotToTheWaiterInArrivalOrder) {
  CpuSlots slots(1);
  CpuSlots::Hold first(&slots, absl::InfiniteFuture());
  ASSERT_TRUE(first.held());
  first.Yield();  // nobody waits: keeps the slot
  EXPECT_TRUE(first.held());
  std::atomic<int> order{0};
  int second_turn = -1, third_turn = -1;
  std::thread second([&] {
    CpuSlots::Hold hold(&slots, absl::InfiniteFuture());
    second_turn = order.fetch_add(1);
  });
  // Each waiter is seen in the queue before the next starts, so the order is
  // the arrival order however slowly a loaded machine schedules them.
  while (slots.waiting() < 1) absl::SleepFor(absl::Microseconds(50));
  std::thread third([&] {
    CpuSlots::Hold hold(&slots, absl::InfiniteFuture());
    third_turn = order.fetch_add(1);
  });
  while (slots.waiting() < 2) absl::SleepFor(absl::Microseconds(50));
  absl::SleepFor(slots.slice());  // held a whole slice: Yield hands it over
  first.Yield();  // to `second`, then back in line behind `third`
  second.join();
  third.join();
  EXPECT_EQ(second_turn, 0);
  EXPECT_EQ(third_turn, 1);
  EXPECT_TRUE(first.held());
}

TEST(CpuSlots, AnUrgentWaiterGoesAheadOfTheQueue) {
  CpuSlots slots(1);
  CpuSlots::Hold first(&slots, absl::InfiniteFuture());
  ASSERT_TRUE(first.held());
  std::atomic<int> order{0};
  int search_turn = -1, urgent_turn = -1;
  std::thread search([&] {
    CpuSlots::Hold hold(&slots, absl::InfiniteFuture());
    search_turn = order.fetch_add(1);
  });
  while (slots.waiting() < 1) absl::SleepFor(absl::Microseconds(50));
  std::thread urgent([&] {
    CpuSlots::Hold hold(&slots, absl::InfiniteFuture(), /*urgent=*/true);
    urgent_turn = order.fetch_add(1);
  });
  while (slots.waiting() < 2) absl::SleepFor(absl::Microseconds(50));
  absl::SleepFor(slots.slice());
  first.Yield();  // to the urgent waiter, though it came second
  urgent.join();
  search.join();
  EXPECT_EQ(urgent_turn, 0);
  EXPECT_EQ(search_turn, 1);
  EXPECT_TRUE(first.held());
}

TEST(CpuSlots, AnUrgentWaiterEndsTheTurnBeforeTheSliceRunsOut) {
  // A 10 s slice: only the urgent waiter can make the turn end now.
  CpuSlots slots(1, absl::Seconds(10));
  CpuSlots::Hold first(&slots, absl::InfiniteFuture());
  ASSERT_TRUE(first.held());
  std::thread search([&] { CpuSlots::Hold hold(&slots, absl::InfiniteFuture()); });
  while (slots.waiting() < 1) absl::SleepFor(absl::Microseconds(50));
  EXPECT_FALSE(first.TurnIsOver()) << "a search waiting must wait for the slice";
  std::atomic<bool> advanced{false};
  std::thread urgent([&] {
    CpuSlots::Hold hold(&slots, absl::InfiniteFuture(), /*urgent=*/true);
    advanced = hold.held();
  });
  while (slots.waiting() < 2) absl::SleepFor(absl::Microseconds(50));
  EXPECT_TRUE(first.TurnIsOver());
  ASSERT_TRUE(first.Requeue());  // the urgent one, then the search, then back here
  urgent.join();
  search.join();
  EXPECT_TRUE(advanced.load());
  EXPECT_FALSE(first.TurnIsOver());
}

TEST(CpuSlots, NoSlotsMeansNoAdmissionControl) {
  CpuSlots::Hold hold(nullptr, absl::InfiniteFuture());
  EXPECT_FALSE(hold.held());
  hold.Yield();
  EXPECT_FALSE(hold.held());
}

}  // namespace
}  // namespace pomcpe
