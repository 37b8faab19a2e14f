// Copyright 2026 The pomcpe Authors.
//
// The storage of a search tree's nodes: a growable array addressed by index,
// kept in blocks that double in size (64, 128, 256, ... elements) up to a
// cap (1024 by default), then stay at the cap. Unlike
// std::vector it never moves its elements, so growing the tree never pauses
// the search: doubling a vector of a large tree copies it into fresh pages
// while a Plan's budget runs (docs/pomcpe.md §5 has the pauses). Doubling
// blocks keep a small tree small (an idle session holds 64 nodes' worth, not
// thousands); the cap keeps every block under glibc's mmap threshold
// (128 KiB), so a freed tree's blocks are recycled by malloc instead of
// being unmapped and faulted in again. Blocks
// are kept when the arena is cleared, so a tree rebuilt after Advance reuses
// the same memory.

#ifndef POMCPE_PLANNER_NODE_ARENA_H_
#define POMCPE_PLANNER_NODE_ARENA_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace pomcpe {

template <typename T>
class NodeArena {
 public:
  static constexpr int kFirstBlockLog2 = 6;  // the first block holds 64

  // Blocks hold at most 2^max_block_log2 elements (>= 64); append(n) needs
  // n <= 2^max_block_log2.
  explicit NodeArena(int max_block_log2 = 10)
      : cap_log2_(max_block_log2 < kFirstBlockLog2 ? kFirstBlockLog2 : max_block_log2),
        doubling_blocks_(cap_log2_ - kFirstBlockLog2 + 1),
        doubling_end_(((size_t{1} << doubling_blocks_) - 1) << kFirstBlockLog2) {}

  T& operator[](size_t i) { return *Locate(i); }
  const T& operator[](size_t i) const { return *Locate(i); }
  T& back() { return (*this)[size_ - 1]; }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return BlockStart(blocks_.size()); }

  static constexpr bool kTrivial = std::is_trivially_destructible_v<T>;

  // Appends a default-constructed element (or `value`).
  void push_back(T value = T()) {
    if (size_ == capacity()) AddBlock();
    (*this)[size_++] = std::move(value);
  }
  // Appends `n` default-constructed elements stored contiguously, so that
  // &arena[first] + k is element first + k, and returns `first`. When they
  // do not fit in the rest of the current block, that rest is skipped (its
  // elements stay default-constructed and unused): the waste is less than
  // n per block.
  size_t append(size_t n) {
    size_t first = size_;
    while (true) {
      if (first == capacity()) AddBlock();
      const size_t end = BlockStart(BlockOf(first) + 1);
      if (first + n <= end) break;
      first = end;
    }
    if constexpr (kTrivial) {
      T* run = Locate(first);  // contiguous: one lookup for the whole run
      std::fill(run, run + n, T());
    }
    size_ = first + n;  // otherwise elements past size_ are default-constructed
    return first;
  }

  // Resets every element (freeing what it holds) and keeps the blocks.
  void clear() {
    // Elements that own nothing are reset when reused instead, so clearing
    // a large tree's action nodes costs nothing.
    if constexpr (!kTrivial) {
      for (size_t i = 0; i < size_; ++i) (*this)[i] = T();
    }
    size_ = 0;
  }

  void swap(NodeArena& other) noexcept {
    blocks_.swap(other.blocks_);
    std::swap(size_, other.size_);
    std::swap(cap_log2_, other.cap_log2_);
    std::swap(doubling_blocks_, other.doubling_blocks_);
    std::swap(doubling_end_, other.doubling_end_);
  }

 private:
  // Block b holds the indices [BlockStart(b), BlockStart(b + 1)).
  size_t BlockStart(size_t b) const {
    if (b < doubling_blocks_) return ((size_t{1} << b) - 1) << kFirstBlockLog2;
    return doubling_end_ + ((b - doubling_blocks_) << cap_log2_);
  }
  size_t BlockOf(size_t i) const {
    if (i >= doubling_end_) return doubling_blocks_ + ((i - doubling_end_) >> cap_log2_);
    const uint64_t shifted = (static_cast<uint64_t>(i) >> kFirstBlockLog2) + 1;
    return static_cast<size_t>(63 - __builtin_clzll(shifted));
  }
  T* Locate(size_t i) const {
    const size_t b = BlockOf(i);
    return &blocks_[b][i - BlockStart(b)];
  }
  void AddBlock() {
    const size_t b = blocks_.size();
    const int log2 = b < doubling_blocks_ ? static_cast<int>(b) + kFirstBlockLog2 : cap_log2_;
    blocks_.push_back(std::make_unique<T[]>(size_t{1} << log2));
  }

  int cap_log2_;
  size_t doubling_blocks_;  // blocks before the first one of the cap's size
  size_t doubling_end_;     // first index past them
  std::vector<std::unique_ptr<T[]>> blocks_;
  size_t size_ = 0;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_NODE_ARENA_H_
