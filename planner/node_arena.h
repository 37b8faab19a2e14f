// Copyright 2026 The pomcpe Authors.
//
// The storage of a search tree's nodes: a growable array addressed by index,
// kept in fixed-size blocks. Unlike std::vector it never moves its elements,
// so growing the tree never pauses the search: on this machine a vector of
// 32 768 belief nodes took 44 ms to double (fresh pages are expensive in a
// VM), which a Plan with a 50 ms budget cannot hide. Blocks are kept when the
// arena is cleared, so a tree rebuilt after Advance reuses the same memory.

#ifndef POMCPE_PLANNER_NODE_ARENA_H_
#define POMCPE_PLANNER_NODE_ARENA_H_

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace pomcpe {

template <typename T>
class NodeArena {
 public:
  static constexpr size_t kBlockSize = 1024;

  T& operator[](size_t i) { return blocks_[i / kBlockSize][i % kBlockSize]; }
  const T& operator[](size_t i) const { return blocks_[i / kBlockSize][i % kBlockSize]; }
  T& back() { return (*this)[size_ - 1]; }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return blocks_.size() * kBlockSize; }

  // Appends a default-constructed element (or `value`).
  void push_back(T value = T()) {
    if (size_ == capacity()) blocks_.push_back(std::make_unique<T[]>(kBlockSize));
    (*this)[size_++] = std::move(value);
  }
  void append(size_t n) {
    for (size_t i = 0; i < n; ++i) push_back();
  }

  // Resets every element (freeing what it holds) and keeps the blocks.
  void clear() {
    for (size_t i = 0; i < size_; ++i) (*this)[i] = T();
    size_ = 0;
  }

  void swap(NodeArena& other) noexcept {
    blocks_.swap(other.blocks_);
    std::swap(size_, other.size_);
  }

 private:
  std::vector<std::unique_ptr<T[]>> blocks_;
  size_t size_ = 0;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_NODE_ARENA_H_
