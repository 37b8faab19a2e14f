// Copyright 2026 The pomcpe Authors.

#include "planner/results.h"

namespace pomcpe {

RootCheckpoint CheckpointOf(const ParticleCounts& particles, uint64_t memory, const Rng& rng) {
  return RootCheckpoint{{particles.entries().begin(), particles.entries().end()}, memory,
                        rng.state()};
}

RootCheckpoint PendingAdvance::Checkpoint() const { return CheckpointOf(particles, memory, rng); }

void MemoryReport::Add(const MemoryReport& other) {
  belief_nodes += other.belief_nodes;
  action_nodes += other.action_nodes;
  node_storage_bytes += other.node_storage_bytes;
  stored_particles += other.stored_particles;
  particle_heap_bytes += other.particle_heap_bytes;
  root_sample_bytes += other.root_sample_bytes;
}

}  // namespace pomcpe
