// Copyright 2026 The pomcpe Authors.

#include "planner/particle_counts.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "planner/entropy.h"

namespace pomcpe {

ParticleCounts::ParticleCounts(const ParticleCounts& other)
    : size_(other.size_),
      capacity_(other.size_ > 1 ? other.size_ : 1),
      buckets_(other.buckets_),
      total_(other.total_),
      nh_(other.nh_) {
  if (capacity_ > 1) {
    heap_ = new Entry[capacity_];
    std::memcpy(heap_, other.data(), size_ * sizeof(Entry));
  } else {
    inline_ = other.size_ == 1 ? *other.data() : Entry{0, 0};
  }
  if (buckets_ > 0) {
    index_.reset(new int32_t[buckets_]);
    std::memcpy(index_.get(), other.index_.get(), buckets_ * sizeof(int32_t));
  }
}

ParticleCounts& ParticleCounts::operator=(const ParticleCounts& other) {
  if (this != &other) *this = ParticleCounts(other);
  return *this;
}

ParticleCounts::ParticleCounts(ParticleCounts&& other) noexcept { TakeFrom(other); }

ParticleCounts& ParticleCounts::operator=(ParticleCounts&& other) noexcept {
  if (this == &other) return *this;
  Release();
  TakeFrom(other);
  return *this;
}

void ParticleCounts::TakeFrom(ParticleCounts& other) {
  size_ = other.size_;
  capacity_ = other.capacity_;
  if (capacity_ > 1) {
    heap_ = other.heap_;
  } else {
    inline_ = other.inline_;
  }
  index_ = std::move(other.index_);
  buckets_ = other.buckets_;
  total_ = other.total_;
  nh_ = other.nh_;
  other.capacity_ = 1;
  other.size_ = 0;
  other.buckets_ = 0;
  other.total_ = 0;
  other.nh_ = 0.0;
}

ParticleCounts::~ParticleCounts() { Release(); }

void ParticleCounts::Release() {
  if (capacity_ > 1) delete[] heap_;
  capacity_ = 1;
  size_ = 0;
  index_.reset();
  buckets_ = 0;
}

int64_t* ParticleCounts::Find(State s) {
  Entry* entries = data();
  if (buckets_ == 0) {
    for (uint32_t i = 0; i < size_; ++i) {
      if (entries[i].state == s) return &entries[i].count;
    }
    return nullptr;
  }
  const size_t mask = buckets_ - 1;
  for (size_t b = Mix64(s) & mask;; b = (b + 1) & mask) {
    const int32_t slot = index_[b];
    if (slot == 0) return nullptr;
    if (entries[slot - 1].state == s) return &entries[slot - 1].count;
  }
}

void ParticleCounts::Rehash(uint32_t buckets) {
  index_.reset(new int32_t[buckets]());
  buckets_ = buckets;
  const size_t mask = buckets - 1;
  const Entry* entries = data();
  for (uint32_t i = 0; i < size_; ++i) {
    size_t b = Mix64(entries[i].state) & mask;
    while (index_[b] != 0) b = (b + 1) & mask;
    index_[b] = static_cast<int32_t>(i + 1);
  }
}

void ParticleCounts::Insert(State s, int64_t count) {
  if (size_ == capacity_) {
    const uint32_t grown = capacity_ > 1 ? capacity_ * 2 : 4;
    Entry* bigger = new Entry[grown];
    std::memcpy(bigger, data(), size_ * sizeof(Entry));
    if (capacity_ > 1) delete[] heap_;
    heap_ = bigger;
    capacity_ = grown;
  }
  data()[size_++] = Entry{s, count};
  if (size_ <= kLinearLimit) return;
  // Keep the load factor at most 1/2.
  if (size_ * 2 > buckets_) {
    Rehash(buckets_ == 0 ? 32 : buckets_ * 2);
    return;
  }
  const size_t mask = buckets_ - 1;
  size_t b = Mix64(s) & mask;
  while (index_[b] != 0) b = (b + 1) & mask;
  index_[b] = static_cast<int32_t>(size_);
}

int64_t ParticleCounts::Add(State s, bool track_entropy) {
  int64_t* count = Find(s);
  const int64_t before = count ? *count : 0;
  if (track_entropy) nh_ += NhIncrease(total_, before);
  if (count) {
    ++*count;
  } else {
    Insert(s, 1);
  }
  ++total_;
  return before;
}

double ParticleCounts::AddTracked(State s) {
  const int64_t n = total_;
  const int64_t before = Add(s, /*track_entropy=*/false);
  const double increase = NhIncrease(n, before);
  nh_ += increase;
  return increase;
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
  for (const Entry& e : entries()) {
    const double p = static_cast<double>(e.count) / n;
    h -= p * std::log(p);
  }
  return h > 0 ? h : 0.0;
}

}  // namespace pomcpe
