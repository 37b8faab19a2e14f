// Copyright 2026 The pomcpe Authors.
//
// A call's time, as the service reads it from gRPC: when the caller stops
// waiting, when a search must stop so that its answer is on the way before
// then, and whether a call is already too late to do anything.
//
// The forms on plain times carry the policy (and its tests); the forms on a
// ServerContext read its deadline and cancellation and call them.

#ifndef POMCPE_SERVER_CALL_DEADLINE_H_
#define POMCPE_SERVER_CALL_DEADLINE_H_

#include <chrono>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "grpcpp/server_context.h"
#include "planner/options.h"

namespace pomcpe {

// The caller's gRPC deadline as an absl::Time: InfiniteFuture for a call
// without one (gRPC's time_point::max()).
absl::Time CallEnd(std::chrono::system_clock::time_point deadline);
absl::Time CallEnd(const grpc::ServerContext& context);

// When the search must end for its answer to reach the caller before
// `call_end`: `margin` before it, or a fifth of the time left at `now` if
// that is less, so that a short deadline keeps most of its time for the
// search. A fifth rather than a tenth: under CPU contention a tenth left too
// little for the answer's write (docs/decisions/0007-deadline-margin.md has
// the measurements).
absl::Time SearchDeadline(absl::Time call_end, absl::Time now, absl::Duration margin);
absl::Time SearchDeadline(const grpc::ServerContext& context, absl::Duration margin);

// DEADLINE_EXCEEDED (or CANCELLED) when the caller can no longer get an
// answer: a call that waited that long (for its session, for its model)
// does nothing, so a client that gave up can retry without its first try
// landing late. A passed deadline cancels the call too: it is named first.
// The message says what the call was doing (`during`) and what came of it
// (`outcome`).
absl::Status Late(const grpc::ServerContext& context,
                  absl::string_view during = "while it waited for the session",
                  absl::string_view outcome = "nothing was done");

// A search with a time budget that had a core for less than half of it was
// starved (more searches than cores): it says so, as one the deadline cut.
// One that ran all of `budget`'s simulations (`simulations`) was not,
// whatever its time.
bool Starved(const Budget& budget, int64_t simulations, absl::Duration on_core);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_CALL_DEADLINE_H_
