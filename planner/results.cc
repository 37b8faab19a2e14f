// Copyright 2026 The pomcpe Authors.

#include "planner/results.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace pomcpe {

std::string ObservationText(const Model& model, const Observation& observation) {
  if (observation.values.empty()) return model.ObservationName(observation.index);
  return absl::StrCat("(",
                      absl::StrJoin(observation.values, ", ",
                                    [](std::string* out, double v) {
                                      absl::StrAppendFormat(out, "%g", v);
                                    }),
                      ")");
}

BeliefSummary SummarizeBelief(const Model& model, const ParticleCounts& particles, double entropy,
                              int top_k) {
  BeliefSummary summary;
  summary.entropy = entropy;
  summary.particles = particles.total();
  summary.distinct_states = particles.distinct();
  std::vector<ParticleCounts::Entry> entries(particles.entries().begin(),
                                             particles.entries().end());
  std::stable_sort(entries.begin(), entries.end(),
                   [](const auto& x, const auto& y) { return x.count > y.count; });
  const double total = static_cast<double>(std::max<int64_t>(particles.total(), 1));
  for (size_t i = 0; i < entries.size() && static_cast<int>(i) < top_k; ++i) {
    summary.top.push_back({entries[i].state, model.StateToString(entries[i].state),
                           static_cast<double>(entries[i].count) / total});
  }
  return summary;
}

BeliefSummary PendingAdvance::Summary(const Model& model, int top_k) const {
  // As the new root computes it (ParticleCounts::RecomputeEntropy, then
  // entropy()), so that the two agree to the bit.
  const double n = static_cast<double>(particles.total());
  const double h = particles.total() > 0 ? n * particles.ComputeEntropy() / n : 0.0;
  return SummarizeBelief(model, particles, h > 0 ? h : 0.0, top_k);
}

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
