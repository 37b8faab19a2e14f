// Copyright 2026 The pomcpe Authors.
//
// Every classic file in models/ parses to the counts and discount recorded in
// models/SOURCES.md (and reference-values.tsv), and a handful of entries per
// file, read off the file by hand, come out as written.

#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "domains/pomdp_file/pomdp.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

std::string ModelPath(const std::string& file) {
  return std::string(POMCPE_MODELS_DIR) + "/" + file;
}

struct Reference {
  std::string file;
  int states, actions, observations;
  double discount;
};

// reference-values.tsv, read at test time so the two cannot drift apart.
std::vector<Reference> ReadReferences() {
  std::ifstream in(ModelPath("reference-values.tsv"));
  std::vector<Reference> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f = absl::StrSplit(line, '\t');
    if (f.size() < 5) continue;
    out.push_back({f[0], std::stoi(f[1]), std::stoi(f[2]), std::stoi(f[3]), std::stod(f[4])});
  }
  return out;
}

TEST(PomdpModels, EveryClassicFileParsesWithTheCountsAndDiscountOfSources) {
  const std::vector<Reference> references = ReadReferences();
  ASSERT_EQ(references.size(), 18u);
  for (const Reference& ref : references) {
    SCOPED_TRACE(ref.file);
    absl::StatusOr<Pomdp> pomdp = ReadPomdpFile(ModelPath(ref.file));
    if (ref.file == "light_maze.pomdp") {
      // Not valid in Cassandra's grammar: 'start:' takes one name (SOURCES.md §3).
      ASSERT_FALSE(pomdp.ok());
      EXPECT_EQ(pomdp.status().code(), absl::StatusCode::kInvalidArgument);
      EXPECT_THAT(std::string(pomdp.status().message()), HasSubstr("light_maze.pomdp:10:"));
      continue;
    }
    ASSERT_TRUE(pomdp.ok()) << pomdp.status();
    EXPECT_EQ(pomdp->num_states, ref.states);
    EXPECT_EQ(pomdp->num_actions, ref.actions);
    EXPECT_EQ(pomdp->num_observations, ref.observations);
    EXPECT_DOUBLE_EQ(pomdp->discount, ref.discount);
    double start = 0;
    for (double p : pomdp->start) start += p;
    EXPECT_NEAR(start, 1.0, 1e-12);
  }
}

TEST(PomdpModels, LightMazeIsRefusedAtItsSecondStartName) {
  absl::StatusOr<Pomdp> pomdp = ReadPomdpFile(ModelPath("light_maze.pomdp"));
  ASSERT_FALSE(pomdp.ok());
  // "start: start-rewardright start-rewardleft": the second name, column 26.
  EXPECT_THAT(std::string(pomdp.status().message()), HasSubstr("light_maze.pomdp:10:26: "));
  EXPECT_THAT(std::string(pomdp.status().message()), HasSubstr("takes one state name"));
}

TEST(PomdpModels, Tiger95HasTheListenAccuracyRewardsAndStartOfThePaper) {
  absl::StatusOr<Pomdp> p = ReadPomdpFile(ModelPath("tiger.95.pomdp"));
  ASSERT_TRUE(p.ok()) << p.status();
  // states: tiger-left tiger-right; actions: listen open-left open-right;
  // observations: tiger-left tiger-right.
  EXPECT_EQ(p->StateName(0), "tiger-left");
  EXPECT_EQ(p->ActionName(2), "open-right");
  EXPECT_DOUBLE_EQ(p->start[0], 0.5);
  EXPECT_DOUBLE_EQ(p->T(0, 0, 0), 1.0);  // T:listen identity
  EXPECT_DOUBLE_EQ(p->T(1, 0, 1), 0.5);  // T:open-left uniform
  EXPECT_DOUBLE_EQ(p->O(0, 0, 0), 0.85);
  EXPECT_DOUBLE_EQ(p->O(0, 1, 0), 0.15);
  EXPECT_DOUBLE_EQ(p->O(1, 1, 1), 0.5);  // O:open-left uniform
  EXPECT_DOUBLE_EQ(p->R(0, 1, 1, 0), -1);
  EXPECT_DOUBLE_EQ(p->R(1, 0, 0, 1), -100);
  EXPECT_DOUBLE_EQ(p->R(1, 1, 0, 0), 10);
  EXPECT_DOUBLE_EQ(p->R(2, 1, 1, 1), -100);
}

TEST(PomdpModels, ParrIncludesOnlyTheStartStateAndShuttleRewardsFollowTheFile) {
  absl::StatusOr<Pomdp> parr = ReadPomdpFile(ModelPath("parr95.95.pomdp"));
  ASSERT_TRUE(parr.ok()) << parr.status();
  int nonzero = 0;
  for (double p : parr->start) nonzero += p > 0;
  EXPECT_EQ(nonzero, 1);  // start include: I
  absl::StatusOr<Pomdp> shuttle = ReadPomdpFile(ModelPath("shuttle.95.pomdp"));
  ASSERT_TRUE(shuttle.ok()) << shuttle.status();
  // "R: GoForward : 6 : 6 : * -3   # What I think..." (a comment after a number)
  EXPECT_DOUBLE_EQ(shuttle->R(1, 6, 6, 0), -3);  // GoForward is action 1
  EXPECT_DOUBLE_EQ(shuttle->R(1, 7, 6, 0), 0);    // the commented-out line stays out
  EXPECT_DOUBLE_EQ(shuttle->start[7], 1.0);  // "0.0 ... 0.0 1.0"
}

TEST(PomdpModels, NoisyOneDRowsAreRenormalisedToExactDistributions) {
  absl::StatusOr<Pomdp> p = ReadPomdpFile(ModelPath("1d.noisy.pomdp"));
  ASSERT_TRUE(p.ok()) << p.status();
  for (int64_t r = 0; r < p->transition.num_rows; ++r) {
    double total = 0;
    for (int64_t k = p->transition.row_start[r]; k < p->transition.row_start[r + 1]; ++k) {
      total += p->transition.value[k];
    }
    EXPECT_NEAR(total, 1.0, 1e-15) << "row " << r;
  }
}

TEST(PomdpModels, HallwayGoalRowsResetToTheStartDistribution) {
  absl::StatusOr<Pomdp> p = ReadPomdpFile(ModelPath("hallway.pomdp"));
  ASSERT_TRUE(p.ok()) << p.status();
  for (int a = 0; a < p->num_actions; ++a) {
    for (int next = 0; next < p->num_states; ++next) {
      ASSERT_NEAR(p->T(a, 56, next), p->start[next], 1e-5);
    }
  }
  EXPECT_DOUBLE_EQ(p->R(0, 3, 56, 0), 1.0);  // R: * : * : 56 : * 1.0 (or similar)
}

}  // namespace
}  // namespace pomcpe
