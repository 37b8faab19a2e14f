// Copyright 2026 The pomcpe Authors.
//
// Every classic file in models/ parses to the counts and discount recorded in
// models/SOURCES.md (and reference-values.tsv), and a handful of entries per
// file, read off the file by hand, come out as written.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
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

TEST(PomdpModels, ARowIsDividedByItsSumTakenInColumnOrderSoEveryProcessReadsTheSameNumbers) {
  // Summed in another order these rows come to 0.9999999999999998 ..
  // 1.0000000000000002; a sum in the order of a hash map's iteration, which
  // changes with the process's hash seed, made the probabilities (and the
  // belief bound built from them) differ in the last bit between runs.
  const std::vector<std::vector<double>> rows = {
      {0.03, 0.07, 0.11, 0.13, 0.17, 0.19, 0.06, 0.09, 0.08, 0.07},
      {0.19, 0.08, 0.03, 0.17, 0.07, 0.13, 0.11, 0.07, 0.06, 0.09},
      {0.07, 0.13, 0.09, 0.19, 0.03, 0.06, 0.17, 0.08, 0.11, 0.07}};
  std::string text =
      "discount: 0.9\nvalues: reward\nstates: 10\nactions: go\nobservations: o\n"
      "T: go identity\nO: go uniform\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    absl::StrAppend(&text, "T: go : ", r, "\n");
    for (double v : rows[r]) absl::StrAppend(&text, v, " ");
    text += "\n";
  }
  absl::StatusOr<Pomdp> p = ParsePomdp(text, "sums.pomdp");
  ASSERT_TRUE(p.ok()) << p.status();
  for (size_t r = 0; r < rows.size(); ++r) {
    double total = 0;
    for (double v : rows[r]) total += v;
    for (size_t next = 0; next < rows[r].size(); ++next) {
      EXPECT_EQ(p->T(0, static_cast<int>(r), static_cast<int>(next)),
                std::min(1.0, rows[r][next] / total))
          << "row " << r << ", next state " << next;
    }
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

// A state/action/observation token as a file writes it: a declared name, or
// an index.
int IndexOf(const std::vector<std::string>& names, const std::string& token) {
  if (names.empty() || std::isdigit(static_cast<unsigned char>(token[0]))) {
    return std::stoi(token);
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == token) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no name " << token;
  return 0;
}

struct Entry {
  const char* file;
  char matrix;  // 'T' (a, s, s'), 'O' (a, s', o) or 'R' (a, s, s', o)
  const char* a;
  const char* x;
  const char* y;
  const char* z;  // R only
  double value;
};

// Read off the files by hand (the line each comes from is quoted).
constexpr Entry kEntries[] = {
    {"tiger.aaai.pomdp", 'O', "listen", "tiger-right", "tiger-right", "", 0.85},
    {"tiger.aaai.pomdp", 'R', "open-right", "tiger-left", "tiger-left", "tiger-right", 10},
    {"1d.noisy.pomdp", 'T', "w0", "middle", "goal", "", 0.1},  // "T: w0" row 2
    {"1d.noisy.pomdp", 'T', "e0", "goal", "left", "", 1.0 / 3},  // 0.333333 x 3, renormalised
    {"1d.noisy.pomdp", 'R', "e0", "middle", "goal", "goal", 1.0},  // R: * : * : goal : goal 1.0
    {"1d.noisy.pomdp", 'R', "e0", "middle", "goal", "nothing", 0.0},
    {"4x3.95.pomdp", 'R', "e", "0", "1", "good", -0.04},  // R: * : 0 : * : * -0.04
    {"cheese.95.pomdp", 'R', "W0", "9", "10", "3", 1.0},  // R: * : * : 10 : * 1.0
    {"concert.pomdp", 'R', "tv", "interested", "bored", "want-to-go", -10},
    {"mit.pomdp", 'T', "0", "0", "0", "", 1.0},   // T: 0 : 0 : 0 1.000000
    {"mit.pomdp", 'O', "0", "0", "0", "", 0.1215},  // O: 0 : 0 : 0 0.121500
    {"mit.pomdp", 'R', "3", "0", "5", "7", -1.0},   // R: 3 : 0 : * : * -1.000000
    {"network.pomdp", 'T', "unrestrict", "s000", "s000", "", 0.5},
    {"network.pomdp", 'R', "unrestrict", "s000", "s000", "up", -20},
    {"paint.95.pomdp", 'R', "ship", "NFL-NBL-PA", "NFL-NBL-PA", "NBL", 1.0},
    {"parr95.95.pomdp", 'T', "0", "I", "hi-A", "", 0.5},  // T : * : I : hi-A 0.5
    {"parr95.95.pomdp", 'O', "2", "I", "I", "", 1.0},     // O : * : I : I 1.0
    {"parr95.95.pomdp", 'R', "1", "plus1", "I", "I", 2.0},  // R: * : plus1 : * : * 2.0
    {"milos-aaai97.pomdp", 'R', "a0", "s0", "s3", "o1", 3.4},  // R : a0 : s0 : * : * 3.4
    {"mini-hall2.pomdp", 'R', "1", "3", "12", "4", 1.0},  // R: * : * : 12 : * 1.000000
    {"web-ad.pomdp", 'T', "1", "SX", "S1", "", 1.0 / 3},  // T: * : SX : S1 0.3333333333333
    {"web-ad.pomdp", 'O', "0", "SX", "OX", "", 1.0},      // O: * : SX : OX 1.0
    {"hallway.pomdp", 'T', "0", "0", "0", "", 1.0},
    {"hallway2.pomdp", 'R', "4", "17", "68", "3", 1.0},  // R: * : * : 68 : * 1.000000
    {"tagavoid.pomdp", 'T', "North", "s0", "s300", "", 0.6},
    {"tagavoid.pomdp", 'O', "Catch", "s0", "o0", "", 1.0},  // O: * : s0 : o0 1.000000
    {"tagavoid.pomdp", 'O', "North", "s0", "o0", "", 0.0},  // overridden: O: North : s0 : o0 0.0
    {"tagavoid.pomdp", 'O', "North", "s0", "yes", "", 1.0},  // O: North : s0 : yes 1.000000
};

TEST(PomdpModels, HandCheckedEntriesOfEachFile) {
  std::map<std::string, Pomdp> cache;
  for (const Entry& e : kEntries) {
    SCOPED_TRACE(absl::StrCat(e.file, " ", std::string(1, e.matrix), ": ", e.a, " : ", e.x,
                              " : ", e.y, " ", e.z));
    auto it = cache.find(e.file);
    if (it == cache.end()) {
      absl::StatusOr<Pomdp> p = ReadPomdpFile(ModelPath(e.file));
      ASSERT_TRUE(p.ok()) << p.status();
      it = cache.emplace(e.file, *std::move(p)).first;
    }
    const Pomdp& p = it->second;
    const int a = IndexOf(p.action_names, e.a);
    const int x = IndexOf(p.state_names, e.x);
    if (e.matrix == 'T') {
      EXPECT_NEAR(p.T(a, x, IndexOf(p.state_names, e.y)), e.value, 1e-6);
    } else if (e.matrix == 'O') {
      EXPECT_NEAR(p.O(a, x, IndexOf(p.observation_names, e.y)), e.value, 1e-6);
    } else {
      EXPECT_DOUBLE_EQ(p.R(a, x, IndexOf(p.state_names, e.y), IndexOf(p.observation_names, e.z)),
                       e.value);
    }
  }
}

}  // namespace
}  // namespace pomcpe
