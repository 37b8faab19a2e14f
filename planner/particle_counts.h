// Copyright 2026 The pomcpe Authors.
//
// The particle multiset of one belief node, kept as a count per distinct
// state, with its entropy maintained in O(1) per added particle.
//
// Distinct states are stored in insertion order, so iteration (and anything
// sampled from it) is the same in every run: absl's hash tables are seeded
// per process and would make seeded runs differ. Lookup is a linear scan for
// a handful of states and an open-addressing index beyond that.
//
// Memory: a set of one distinct state (every new tree node, and most of a
// large tree's nodes) keeps it inline, with no heap allocation: the search
// then allocates nothing for a new leaf, and freeing a discarded subtree
// after Advance costs nothing per such node. 48 bytes inline; a set of m > 1
// distinct states holds 16 bytes per entry on the heap (capacity doubling
// from 4) and, beyond 8 states, a 4-byte index slot per bucket at load <= 1/2.

#ifndef POMCPE_PLANNER_PARTICLE_COUNTS_H_
#define POMCPE_PLANNER_PARTICLE_COUNTS_H_

#include <cstdint>
#include <memory>

#include "absl/types/span.h"
#include "pomcpe/model.h"

namespace pomcpe {

class ParticleCounts {
 public:
  struct Entry {
    State state;
    int64_t count;
  };

  ParticleCounts() = default;
  ParticleCounts(const ParticleCounts& other);
  ParticleCounts& operator=(const ParticleCounts& other);
  ParticleCounts(ParticleCounts&& other) noexcept;
  ParticleCounts& operator=(ParticleCounts&& other) noexcept;
  ~ParticleCounts();

  // Adds one particle of `s`; returns how many particles of `s` there were
  // before. Updates entropy() in O(1) when `track_entropy`.
  int64_t Add(State s, bool track_entropy);
  // Adds one particle of `s`, updating entropy(), and returns how much
  // nh() grew (planner/entropy.h, NhIncrease).
  double AddTracked(State s);

  // Adds `count` particles of `s` at once (entropy not updated; call
  // RecomputeEntropy()).
  void AddMany(State s, int64_t count);

  int64_t total() const { return total_; }
  int64_t distinct() const { return size_; }
  // n H: what the update keeps (it needs no division), and what a parent's
  // sum of its children's n_i H_i adds up.
  double nh() const { return nh_; }
  double entropy() const {
    const double h = total_ > 0 ? nh_ / static_cast<double>(total_) : 0.0;
    return h > 0 ? h : 0.0;
  }
  // In insertion order.
  absl::Span<const Entry> entries() const { return absl::Span<const Entry>(data(), size_); }

  // The entropy from its definition over the current counts.
  double ComputeEntropy() const;
  void RecomputeEntropy() { nh_ = static_cast<double>(total_) * ComputeEntropy(); }

  // Bytes held on the heap, for memory reports.
  size_t HeapBytes() const {
    return (capacity_ > 1 ? capacity_ * sizeof(Entry) : 0) + buckets_ * sizeof(int32_t);
  }

 private:
  static constexpr uint32_t kLinearLimit = 8;
  Entry* data() { return capacity_ > 1 ? heap_ : &inline_; }
  const Entry* data() const { return capacity_ > 1 ? heap_ : &inline_; }
  int64_t* Find(State s);
  void Insert(State s, int64_t count);
  void Rehash(uint32_t buckets);
  void Release();
  // Takes other's storage (this holds none), leaving other empty.
  void TakeFrom(ParticleCounts& other);

  union {
    Entry inline_ = {0, 0};  // capacity_ <= 1
    Entry* heap_;   // capacity_ > 1
  };
  uint32_t size_ = 0;
  uint32_t capacity_ = 1;
  std::unique_ptr<int32_t[]> index_;  // entry index + 1 per bucket, 0 = empty
  uint32_t buckets_ = 0;
  int64_t total_ = 0;
  double nh_ = 0.0;  // total_ times the entropy
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_PARTICLE_COUNTS_H_
