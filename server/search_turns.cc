// Copyright 2026 The pomcpe Authors.

#include "server/search_turns.h"

#include <algorithm>
#include <atomic>

namespace pomcpe {

void AddTurn(const PlanResult& turn, PlanResult* search) {
  const int64_t simulations = search->simulations + turn.simulations;
  const int64_t model_steps = search->model_steps + turn.model_steps;
  const int max_depth = std::max(search->max_depth, turn.max_depth);
  const bool tree_full = search->tree_full || turn.tree_full;
  *search = turn;
  search->simulations = simulations;
  search->model_steps = model_steps;
  search->max_depth = max_depth;
  search->tree_full = tree_full;
}

absl::StatusOr<SearchTurnsResult> SearchInTurns(Planner& planner, Budget budget,
                                                CpuSlots::Hold& core, SearchWorkers* workers,
                                                const std::function<bool()>& abandoned) {
  const absl::Time started = absl::Now();
  // Every turn counts the time from the same start.
  if (budget.started == absl::InfinitePast()) budget.started = started;
  const absl::Time time_end = budget.time > absl::ZeroDuration() ? budget.started + budget.time
                                                                 : absl::InfiniteFuture();
  const absl::Time end = std::min(time_end, budget.deadline);
  const int64_t simulations = budget.simulations;
  std::atomic<bool> turn_over{false};  // set by the hook, read after the turn
  budget.should_stop = [&] {
    if (abandoned && abandoned()) return true;
    if (!core.TurnIsOver()) return false;
    turn_over = true;
    return true;
  };
  SearchTurnsResult out;
  PlanResult& search = out.plan;
  while (true) {
    turn_over = false;
    if (simulations > 0) budget.simulations = simulations - search.simulations;
    absl::StatusOr<PlanResult> turn;
    if (workers != nullptr) {
      workers->Run([&] { turn = planner.Plan(budget); });
    } else {
      turn = planner.Plan(budget);
    }
    if (!turn.ok()) return turn.status();
    out.on_core += turn->elapsed;
    AddTurn(*turn, &search);
    // Ended by the planner itself (budget, deadline) or by the caller.
    if (!turn_over) break;
    // Handed over: wait here, at this thread's priority, so that a deadline
    // passing in the queue is answered at once from the tree as it is.
    search.stopped_early = end == budget.deadline && end < time_end;
    if (!core.Requeue() || absl::Now() >= end) break;
    if (simulations > 0 && search.simulations >= simulations) break;
  }
  // A search that ran all its simulations did not stop early, though a
  // turn handed over on the way said so.
  if (simulations > 0 && search.simulations >= simulations) search.stopped_early = false;
  search.elapsed = absl::Now() - started;
  return out;
}

}  // namespace pomcpe
