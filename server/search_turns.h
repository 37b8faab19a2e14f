// Copyright 2026 The pomcpe Authors.
//
// One Plan's search in turns of the cores it holds (server/cpu_slots.h):
// each turn is one Planner::Plan call; when others wait for a core, the
// turn ends after a slice, the cores go to the first in line, and this
// thread queues for its next turn. The budget's time counts from its start
// across every turn, so waiting in the queue is the caller's time too, and
// a deadline that passes in the queue is answered at once from the tree as
// the turns left it.

#ifndef POMCPE_SERVER_SEARCH_TURNS_H_
#define POMCPE_SERVER_SEARCH_TURNS_H_

#include <functional>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "planner/planner.h"
#include "server/cpu_slots.h"
#include "server/search_workers.h"

namespace pomcpe {

struct SearchTurnsResult {
  // The whole search's: counts added up, the tree's statistics as the last
  // turn left them, elapsed from the first turn.
  PlanResult plan;
  // The time the turns searched (on a core).
  absl::Duration on_core;
};

// Runs `budget`'s search on `planner` in turns of the slots `core` holds
// (its Hold: TurnIsOver ends a turn, Requeue waits for the next). `workers`
// (may be null) runs each turn on a background search thread. `abandoned`
// is polled as the search goes (about once a millisecond, Budget's
// should_stop): true stops the search where it is, for a caller that left
// or a session that was deleted. Planner::Plan's errors are returned.
absl::StatusOr<SearchTurnsResult> SearchInTurns(Planner& planner, Budget budget,
                                                CpuSlots::Hold& core, SearchWorkers* workers,
                                                const std::function<bool()>& abandoned);

// Adds one turn of a search to the search so far: the turn's tree
// statistics replace the earlier ones (the tree carries them over), counts
// add up.
void AddTurn(const PlanResult& turn, PlanResult* search);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_SEARCH_TURNS_H_
