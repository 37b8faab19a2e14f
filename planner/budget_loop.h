// Copyright 2026 The pomcpe Authors.
//
// The loop that runs a search's simulations until its Budget (options.h) is
// spent. Internal to the planner: the single-tree search and the shared-tree
// search's first thread run their simulations through it.

#ifndef POMCPE_PLANNER_BUDGET_LOOP_H_
#define POMCPE_PLANNER_BUDGET_LOOP_H_

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "planner/options.h"

namespace pomcpe {

// Calls `simulate_once()` until the budget's simulations are done, its time
// or deadline has passed, `cancel` is set or `should_stop()` returns true;
// `simulate_once` returns false when it has nothing left to do (it ran no
// simulation). The first call is always made. `start` is when the Plan call
// began. Returns the simulations run; *stopped_early says whether the
// deadline (before the budget's time), the cancel flag or should_stop ended
// them.
template <typename SimulateOnce>
int64_t RunWithinBudget(const Budget& budget, std::chrono::steady_clock::time_point start,
                        SimulateOnce&& simulate_once, bool* stopped_early) {
  using Clock = std::chrono::steady_clock;
  *stopped_early = false;
  // The time limit is the budget's time or what is left before the deadline,
  // whichever is shorter; only the latter counts as stopping early.
  absl::Duration limit = absl::InfiniteDuration();
  if (budget.time > absl::ZeroDuration()) {
    limit = budget.time;
    if (budget.started != absl::InfinitePast()) {
      limit -= std::max(absl::ZeroDuration(), absl::Now() - budget.started);
    }
  }
  bool deadline_first = false;
  if (budget.deadline != absl::InfiniteFuture()) {
    const absl::Duration left = budget.deadline - absl::Now();
    deadline_first = left < limit;
    limit = std::min(limit, left);
  }
  const bool timed = limit != absl::InfiniteDuration();
  const Clock::time_point end =
      timed ? start + absl::ToChronoNanoseconds(std::max(limit, absl::ZeroDuration()))
            : Clock::time_point::max();

  // Reading the clock costs about as much as a short simulation: read it
  // every `interval` simulations, adapted so that checks are ~20 us apart.
  int64_t interval = 1, next_check = 1;
  Clock::time_point last_check = start, last_poll = start;
  int64_t done = 0;
  while (true) {
    if (!simulate_once()) break;
    ++done;
    if (budget.simulations > 0 && done >= budget.simulations) break;
    if (budget.cancel != nullptr && budget.cancel->load(std::memory_order_relaxed)) {
      *stopped_early = true;
      break;
    }
    if ((timed || budget.should_stop) && done >= next_check) {
      Clock::time_point now = Clock::now();
      if (now >= end) {
        *stopped_early = deadline_first;
        break;
      }
      // The hook may cost far more than a clock read (an RPC's
      // IsCancelled() takes locks): poll it about once a millisecond.
      if (budget.should_stop && now - last_poll >= std::chrono::milliseconds(1)) {
        if (budget.should_stop()) {
          *stopped_early = true;
          break;
        }
        // It may have blocked: time the next interval from here.
        last_check = last_poll = now = Clock::now();
        if (now >= end) {
          *stopped_early = deadline_first;
          break;
        }
        next_check = done + interval;
        continue;
      }
      const auto gap = now - last_check;
      if (gap < std::chrono::microseconds(10) && interval < 4096) interval *= 2;
      if (gap > std::chrono::microseconds(40) && interval > 1) interval /= 2;
      last_check = now;
      next_check = done + interval;
    }
  }
  return done;
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_BUDGET_LOOP_H_
