// Copyright 2026 The pomcpe Authors.
//
// What loading a .pomdp model may cost: the limits a server derives from the
// largest text it accepts (PomdpLimits::ForModelBytes) take every classic
// file at its own size, refuse small files that expand to large models
// before the memory is taken, and a load stops when it is interrupted.

#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "domains/pomdp_file/file_model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

std::string Preamble(int states, int actions, int observations) {
  return absl::StrCat("discount: 0.95\nvalues: reward\nstates: ", states, "\nactions: ", actions,
                      "\nobservations: ", observations, "\n");
}

// Peak resident memory of this process so far, in KiB.
long PeakRssKib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

absl::StatusOr<std::unique_ptr<Model>> Load(const std::string& text, const PomdpLimits& limits,
                                            const std::string& params = "rollout=mdp") {
  return MakePomdpModelFromText(params, text, "m.pomdp", limits);
}

TEST(PomdpLimits, EveryClassicFileLoadsWithinTheLimitsOfAServerTakingJustItsSize) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(POMCPE_MODELS_DIR)) {
    if (entry.path().extension() != ".pomdp" || entry.path().filename() == "light_maze.pomdp") {
      continue;
    }
    SCOPED_TRACE(entry.path().filename().string());
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const PomdpLimits limits = PomdpLimits::ForModelBytes(static_cast<int64_t>(text.str().size()));
    absl::StatusOr<std::unique_ptr<Model>> model = Load(text.str(), limits);
    EXPECT_TRUE(model.ok()) << model.status();
    ++loaded;
  }
  EXPECT_EQ(loaded, 17);
}

TEST(PomdpLimits, ScaleWithTheLargestTextAccepted) {
  const PomdpLimits small = PomdpLimits::ForModelBytes(int64_t{1} << 20);
  const PomdpLimits large = PomdpLimits::ForModelBytes(int64_t{8} << 20);
  EXPECT_EQ(small.max_file_bytes, int64_t{1} << 20);
  EXPECT_EQ(small.max_rows, int64_t{1} << 17);  // 8 bytes a row
  EXPECT_EQ(small.max_nonzeros, int64_t{1} << 19);  // 2 bytes an entry
  EXPECT_EQ(large.max_rows, 8 * small.max_rows);
  EXPECT_EQ(large.max_compiled_rewards, 8 * small.max_compiled_rewards);
  // 40 000 states x 4 actions = 160 000 rows in a 120-byte file.
  const std::string rows = Preamble(40000, 4, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n";
  absl::StatusOr<std::unique_ptr<Model>> refused = Load(rows, small);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(refused.status().message()),
              HasSubstr("160000 rows of T, more than the limit of 131072"));
  EXPECT_TRUE(Load(rows, large).ok());
}

TEST(PomdpLimits, RewardsByObservationAreRefusedBeforeTheirMemoryIsTaken) {
  // 147 bytes asking for 30 000 x 16 384 doubles (3.9 GB): the reward of
  // every transition out of state 0 depends on the observation.
  const std::string text = Preamble(30000, 1, 16384) +
                           "T: 0 : * : 0 1.0\nT: 0 : 0 uniform\nO: * : * : 0 1.0\n"
                           "R: 0 : 0 : * : 0 1.0\n";
  const long before = PeakRssKib();
  absl::StatusOr<std::unique_ptr<Model>> model =
      Load(text, PomdpLimits::ForModelBytes(int64_t{8} << 20));
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(model.status().message()),
              HasSubstr("more transitions than the limit of 4194304 compiled rewards"));
  // The limit's own 32 MiB, and the parse's scratch, at most.
  EXPECT_LT(PeakRssKib() - before, 160 * 1024);
}

TEST(PomdpLimits, DenseWildcardsAreRefusedAtTheirEntryNotAfterFillingMemory) {
  const PomdpLimits limits = PomdpLimits::ForModelBytes(int64_t{1} << 20);
  // 4 000 states: a uniform T is 16 million entries from one line.
  absl::StatusOr<std::unique_ptr<Model>> model =
      Load(Preamble(4000, 1, 2) + "T: * uniform\nO: * uniform\n", limits);
  ASSERT_FALSE(model.ok());
  EXPECT_THAT(std::string(model.status().message()),
              HasSubstr("m.pomdp:6:1: T would hold more than 524288 non-zero probabilities"));
}

TEST(PomdpLimits, AnInterruptionEndsTheLoadWithItsStatus) {
  PomdpLimits limits = PomdpLimits::ForModelBytes(int64_t{8} << 20);
  int polls = 0;
  limits.interrupted = [&polls] {
    return ++polls < 3 ? absl::OkStatus() : absl::CancelledError("the caller left");
  };
  absl::StatusOr<std::unique_ptr<Model>> model =
      Load(Preamble(100000, 10, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n", limits);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), absl::StatusCode::kCancelled);
  EXPECT_THAT(std::string(model.status().message()),
              HasSubstr("the caller left (the model was loading, at m.pomdp:6)"));
  EXPECT_EQ(polls, 3);
  // Without the interruption the same model loads: it is within the limits.
  limits.interrupted = nullptr;
  EXPECT_TRUE(Load(Preamble(100000, 10, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n", limits)
                  .ok());
}

TEST(PomdpLimits, CompilingAndSolvingPollTheInterruptionToo) {
  // Parsing this is 20 000 units of work, less than one poll's worth;
  // value iteration over 1 000 states x 4 actions is millions.
  std::string text = Preamble(1000, 4, 1) + "T: * : * : 0 0.5\nT: * : * : 1 0.5\nO: * : * : 0 1\n";
  for (int s = 0; s < 1000; s += 7) absl::StrAppend(&text, "R: * : ", s, " : * : * ", s + 1, "\n");
  PomdpLimits limits = PomdpLimits::ForModelBytes(int64_t{8} << 20);
  int polls = 0;
  limits.interrupted = [&polls] {
    ++polls;
    return absl::DeadlineExceededError("the deadline passed");
  };
  absl::StatusOr<std::unique_ptr<Model>> model = Load(text, limits);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(polls, 1);
}

}  // namespace
}  // namespace pomcpe
