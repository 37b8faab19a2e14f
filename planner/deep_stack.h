// Copyright 2026 The pomcpe Authors.
//
// A thread with a stack of a chosen size. The one-tree search recurses once
// per tree level (TreeSearch::Simulate), and a client may ask for a horizon of
// 100 000 levels: deeper than the stack of any thread that happens to call
// Plan (gRPC's, a worker's). Such searches run on a thread whose stack is
// sized for the horizon; its pages are committed only as deep as the tree
// actually goes.

#ifndef POMCPE_PLANNER_DEEP_STACK_H_
#define POMCPE_PLANNER_DEEP_STACK_H_

#include <cstddef>

#include "absl/functional/function_ref.h"

namespace pomcpe {

// Runs `work` on a new thread whose stack holds `stack_bytes`, and waits for
// it to finish. False, with `work` not run, when the thread cannot be made
// (the address space or the thread count is exhausted). What `work` throws
// is rethrown here, on the caller's thread.
bool RunOnStack(size_t stack_bytes, absl::FunctionRef<void()> work);

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_DEEP_STACK_H_
