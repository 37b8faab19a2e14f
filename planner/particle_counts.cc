// Copyright 2026 The pomcpe Authors.

#include "planner/particle_counts.h"

#include <cmath>

#include "planner/entropy.h"

namespace pomcpe {

int64_t* ParticleCounts::Find(State s) {
  if (index_.empty()) {
    for (Entry& e : entries_) {
      if (e.state == s) return &e.count;
    }
    return nullptr;
  }
  const size_t mask = index_.size() - 1;
  for (size_t b = Mix64(s) & mask;; b = (b + 1) & mask) {
    const int32_t slot = index_[b];
    if (slot == 0) return nullptr;
    if (entries_[slot - 1].state == s) return &entries_[slot - 1].count;
  }
}

void ParticleCounts::Rehash(size_t buckets) {
  index_.assign(buckets, 0);
  const size_t mask = buckets - 1;
  for (size_t i = 0; i < entries_.size(); ++i) {
    size_t b = Mix64(entries_[i].state) & mask;
    while (index_[b] != 0) b = (b + 1) & mask;
    index_[b] = static_cast<int32_t>(i + 1);
  }
}

void ParticleCounts::Insert(State s, int64_t count) {
  entries_.push_back(Entry{s, count});
  if (entries_.size() <= kLinearLimit) return;
  // Keep the load factor at most 1/2.
  if (entries_.size() * 2 > index_.size()) {
    Rehash(index_.empty() ? 32 : index_.size() * 2);
    return;
  }
  const size_t mask = index_.size() - 1;
  size_t b = Mix64(s) & mask;
  while (index_[b] != 0) b = (b + 1) & mask;
  index_[b] = static_cast<int32_t>(entries_.size());
}

int64_t ParticleCounts::Add(State s, bool track_entropy) {
  int64_t* count = Find(s);
  const int64_t before = count ? *count : 0;
  if (track_entropy) entropy_ = EntropyAfterAdd(entropy_, total_, before);
  if (count) {
    ++*count;
  } else {
    Insert(s, 1);
  }
  ++total_;
  return before;
}

void ParticleCounts::AddMany(State s, int64_t n) {
  if (n <= 0) return;
  if (int64_t* count = Find(s)) {
    *count += n;
  } else {
    Insert(s, n);
  }
  total_ += n;
}

double ParticleCounts::ComputeEntropy() const {
  if (total_ == 0) return 0.0;
  const double n = static_cast<double>(total_);
  double h = 0.0;
  for (const Entry& e : entries_) {
    const double p = static_cast<double>(e.count) / n;
    h -= p * std::log(p);
  }
  return h > 0 ? h : 0.0;
}

}  // namespace pomcpe
