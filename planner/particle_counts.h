// Copyright 2026 The pomcpe Authors.
//
// The particle multiset of one belief node, kept as a count per distinct
// state, with its entropy maintained in O(1) per added particle.
//
// Distinct states are stored in insertion order, so iteration (and anything
// sampled from it) is the same in every run: absl's hash tables are seeded
// per process and would make seeded runs differ. Lookup is a linear scan for
// a handful of states and an open-addressing index beyond that.

#ifndef POMCPE_PLANNER_PARTICLE_COUNTS_H_
#define POMCPE_PLANNER_PARTICLE_COUNTS_H_

#include <cstdint>
#include <vector>

#include "domains/model.h"

namespace pomcpe {

class ParticleCounts {
 public:
  struct Entry {
    State state;
    int64_t count;
  };

  // Adds one particle of `s`; returns how many particles of `s` there were
  // before. Updates entropy() in O(1) when `track_entropy`.
  int64_t Add(State s, bool track_entropy);

  // Adds `count` particles of `s` at once (entropy not updated; call
  // RecomputeEntropy()).
  void AddMany(State s, int64_t count);

  int64_t total() const { return total_; }
  int64_t distinct() const { return static_cast<int64_t>(entries_.size()); }
  double entropy() const { return entropy_; }
  const std::vector<Entry>& entries() const { return entries_; }

  // The entropy from its definition over the current counts.
  double ComputeEntropy() const;
  void RecomputeEntropy() { entropy_ = ComputeEntropy(); }

  // Bytes held on the heap, for memory reports.
  size_t HeapBytes() const {
    return entries_.capacity() * sizeof(Entry) + index_.capacity() * sizeof(int32_t);
  }

 private:
  static constexpr size_t kLinearLimit = 8;
  int64_t* Find(State s);
  void Insert(State s, int64_t count);
  void Rehash(size_t buckets);

  std::vector<Entry> entries_;
  std::vector<int32_t> index_;  // entry index + 1 per bucket, 0 = empty
  int64_t total_ = 0;
  double entropy_ = 0.0;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_PARTICLE_COUNTS_H_
