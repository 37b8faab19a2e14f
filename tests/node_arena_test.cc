// Copyright 2026 The pomcpe Authors.

#include "planner/node_arena.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace pomcpe {
namespace {

TEST(NodeArena, IndicesSurviveGrowthAcrossEveryBlockBoundary) {
  NodeArena<int> arena;
  std::vector<int*> addresses;
  for (int i = 0; i < 5000; ++i) {
    arena.push_back(i);
    addresses.push_back(&arena[i]);
  }
  for (int i = 0; i < 5000; ++i) {
    ASSERT_EQ(arena[i], i) << "index " << i;
    ASSERT_EQ(&arena[i], addresses[i]) << "element " << i << " moved";
  }
  // 64 + 128 + 256 + 512 + 1024, then 1024 per block: 1984 + 3 * 1024.
  EXPECT_EQ(arena.capacity(), 5056u);
}

TEST(NodeArena, BlocksStopDoublingAtTheCap) {
  NodeArena<int> arena(/*max_block_log2=*/7);
  for (int i = 0; i < 1000; ++i) arena.push_back(i);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(arena[i], i);
  // 64 + 128, then blocks of 128.
  EXPECT_EQ(arena.capacity(), 192u + 7 * 128u);
  NodeArena<int> big(/*max_block_log2=*/12);
  // A run larger than the default cap starts in the first block that holds
  // it (64 + ... + 2048 = 4032 skipped).
  const size_t first = big.append(3000);
  EXPECT_EQ(first, 4032u);
  EXPECT_EQ(&big[first] + 2999, &big[first + 2999]);
}

TEST(NodeArena, StartsWithOneSmallBlock) {
  NodeArena<int> arena;
  EXPECT_EQ(arena.capacity(), 0u);
  arena.push_back(1);
  EXPECT_EQ(arena.capacity(), 64u);
  // 64 more do not fit behind the first: they start the second block.
  EXPECT_EQ(arena.append(64), 64u);
  EXPECT_EQ(arena.size(), 128u);
  EXPECT_EQ(arena.capacity(), 192u);
  EXPECT_EQ(arena[64], 0);
}

TEST(NodeArena, AppendedRunsAreContiguousEvenWhenLargerThanABlock) {
  NodeArena<int> arena;
  for (size_t n : {13u, 13u, 13u, 13u, 13u, 200u, 7u, 1000u, 1024u, 5u, 1024u}) {
    const size_t first = arena.append(n);
    for (size_t k = 0; k < n; ++k) {
      ASSERT_EQ(&arena[first] + k, &arena[first + k]) << "run of " << n << " at " << first;
      arena[first + k] = static_cast<int>(k);
    }
    EXPECT_EQ(arena.size(), first + n);
  }
  // The fifth run of 13 (52..64) does not fit in the first block's 64.
  NodeArena<int> small;
  for (int i = 0; i < 4; ++i) small.append(13);
  EXPECT_EQ(small.append(13), 64u);
}

TEST(NodeArena, ClearResetsElementsAndKeepsBlocks) {
  NodeArena<std::string> arena;
  for (int i = 0; i < 300; ++i) arena.push_back(std::string(40, 'x'));
  const size_t capacity = arena.capacity();
  arena.clear();
  EXPECT_EQ(arena.size(), 0u);
  EXPECT_EQ(arena.capacity(), capacity);
  arena.append(300);
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(arena[i].empty()) << "index " << i;
}

}  // namespace
}  // namespace pomcpe
