// Copyright 2026 The pomcpe Authors.
//
// A planner without its tree: what a session store keeps, and how a
// planner continues from it (planner.h, RootCheckpoint).

#include <cstdint>

#include "absl/strings/str_cat.h"
#include "planner/planner.h"
#include "planner/search.h"
#include "port/model_fault.h"

namespace pomcpe {

RootCheckpoint Planner::Checkpoint() const { return search_->Checkpoint(); }

absl::Status Planner::Restore(const RootCheckpoint& checkpoint, uint64_t stream) {
  if (checkpoint.particles.empty()) {
    return absl::InvalidArgumentError("the checkpoint holds no particles");
  }
  if (!Rng::ValidState(checkpoint.rng)) {
    return absl::InvalidArgumentError("the checkpoint's generator state is all zero");
  }
  try {
    return RestoreChecked(checkpoint, stream);
  } catch (...) {
    return CaughtModelFault("restoring the planner from its checkpoint",
                            "the planner is as it was");
  }
}

absl::Status Planner::RestoreChecked(const RootCheckpoint& checkpoint, uint64_t stream) {
  ParticleCounts particles;
  int64_t total = 0;
  for (const ParticleCounts::Entry& e : checkpoint.particles) {
    if (e.count < 1 || e.count > kMaxParticles - total) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the checkpoint's particle counts must be positive and add up to at most ",
          kMaxParticles, "; state ", e.state, " has ", e.count));
    }
    if (!model_->IsValidState(e.state)) {
      return absl::InvalidArgumentError(
          absl::StrCat("the checkpoint holds ", e.state, ", which is not a state of this model"));
    }
    total += e.count;
    particles.AddMany(e.state, e.count);
  }
  if (particles.distinct() != static_cast<int64_t>(checkpoint.particles.size())) {
    return absl::InvalidArgumentError("the checkpoint lists a state more than once");
  }
  search_->Restore(particles, checkpoint.memory, Rng::FromState(checkpoint.rng), stream);
  return absl::OkStatus();
}

void Planner::DiscardTree(uint64_t stream) {
  // A planner's own checkpoint is always valid; only its model may fail
  // it, by throwing. Then each tree keeps its root, without the reseeding.
  if (!Restore(Checkpoint(), stream).ok()) search_->DropTrees();
}

}  // namespace pomcpe
