// Copyright 2026 The pomcpe Authors.
//
// FileModel against the parsed file it was built from: compiled rewards equal
// the file's rules on every transition of every classic file, Step() draws
// (s', o) with the file's probabilities under both row samplers, and the
// registry builds it from a path.

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "domains/pomdp_file/file_model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/transition_check.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

std::string ModelPath(const std::string& file) {
  return std::string(POMCPE_MODELS_DIR) + "/" + file;
}

std::unique_ptr<FileModel> Build(const std::string& path, FileModelOptions options = {}) {
  absl::StatusOr<Pomdp> p = ReadPomdpFile(path);
  EXPECT_TRUE(p.ok()) << p.status();
  absl::StatusOr<std::unique_ptr<FileModel>> m = FileModel::Create(*std::move(p), options);
  EXPECT_TRUE(m.ok()) << m.status();
  return *std::move(m);
}

constexpr const char* kClassicFiles[] = {
    "tiger.95.pomdp", "tiger.aaai.pomdp", "4x3.95.pomdp", "shuttle.95.pomdp",
    "cheese.95.pomdp", "parr95.95.pomdp", "concert.pomdp", "network.pomdp", "mit.pomdp",
    "milos-aaai97.pomdp", "mini-hall2.pomdp", "paint.95.pomdp", "1d.noisy.pomdp",
    "web-ad.pomdp", "hallway.pomdp", "hallway2.pomdp", "tagavoid.pomdp"};

TEST(FileModel, CompiledRewardsEqualTheFilesRulesOnEveryTransitionOfEveryFile) {
  for (const char* file : kClassicFiles) {
    SCOPED_TRACE(file);
    const std::unique_ptr<FileModel> model = Build(ModelPath(file));
    const Pomdp& p = model->pomdp();
    double lo = INFINITY, hi = -INFINITY;
    int64_t checked = 0;
    for (int s = 0; s < p.num_states; ++s) {
      for (int a = 0; a < p.num_actions; ++a) {
        double total = 0;
        for (const Transition& t : model->Transitions(s, a)) {
          const int next = static_cast<int>(t.next);
          ASSERT_DOUBLE_EQ(t.reward, p.R(a, s, next, t.observation))
              << "a=" << a << " s=" << s << " s'=" << next << " o=" << t.observation;
          ASSERT_DOUBLE_EQ(t.probability, p.T(a, s, next) * p.O(a, next, t.observation));
          total += t.probability;
          lo = std::min(lo, t.reward);
          hi = std::max(hi, t.reward);
          ++checked;
        }
        ASSERT_NEAR(total, 1.0, 1e-12);
      }
    }
    EXPECT_GT(checked, 0);
    EXPECT_DOUBLE_EQ(model->min_reward(), lo);
    EXPECT_DOUBLE_EQ(model->max_reward(), hi);
  }
}

TEST(FileModel, StepDrawsTheFilesProbabilitiesWithBothSamplers) {
  for (RowSampling sampling : {RowSampling::kAlias, RowSampling::kCumulative}) {
    FileModelOptions options;
    options.sampling = sampling;
    SCOPED_TRACE(sampling == RowSampling::kAlias ? "alias" : "cumulative");
    const std::unique_ptr<FileModel> tiger = Build(ModelPath("tiger.95.pomdp"), options);
    ExpectStepFollowsTransitions(*tiger, 0, 0);  // listen: 0.85 / 0.15
    ExpectStepFollowsTransitions(*tiger, 1, 1);  // open: uniform state and observation
    // Rows longer than the cumulative sampler's linear scan.
    const std::unique_ptr<FileModel> tag = Build(ModelPath("tagavoid.pomdp"), options);
    for (State s : {State{0}, State{400}, State{869}}) ExpectStepFollowsTransitions(*tag, s, 0);
    const std::unique_ptr<FileModel> matrices =
        Build(std::string(POMCPE_TEST_DATA_DIR) + "/matrices.pomdp", options);
    ExpectStepFollowsTransitions(*matrices, 0, 2);
  }
}

TEST(FileModel, InitialStatesFollowTheStartDistribution) {
  const std::unique_ptr<FileModel> model =
      Build(std::string(POMCPE_TEST_DATA_DIR) + "/counts.pomdp");
  Rng rng(5);
  int count[3] = {0, 0, 0};
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) ++count[model->SampleInitialState(rng)];
  const double want[3] = {0.2, 0.3, 0.5};
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(count[s] / double{kDraws}, want[s], 0.007) << s;
}

TEST(FileModel, MdpRolloutOpensTheDoorAwayFromTheTiger) {
  FileModelOptions options;
  options.mdp_rollout = true;
  const std::unique_ptr<FileModel> tiger = Build(ModelPath("tiger.95.pomdp"), options);
  ASSERT_TRUE(tiger->has_rollout_policy());
  Rng rng(1);
  EXPECT_EQ(tiger->ActionName(tiger->RolloutAction(0, 0, rng)), "open-right");  // tiger left
  EXPECT_EQ(tiger->ActionName(tiger->RolloutAction(1, 0, rng)), "open-left");
  EXPECT_FALSE(Build(ModelPath("tiger.95.pomdp"))->has_rollout_policy());
}

TEST(FileModel, RegistryBuildsItFromAPathAndSaysWhatIsMissing) {
  absl::StatusOr<std::unique_ptr<Model>> model =
      MakeModel("pomdp_file", absl::StrCat("path=", ModelPath("tiger.95.pomdp")));
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ((*model)->num_states(), 2);
  EXPECT_EQ((*model)->ActionName(0), "listen");
  EXPECT_TRUE((*model)->has_rollout_policy());  // rollout=mdp by default

  absl::StatusOr<std::unique_ptr<Model>> missing = MakeModel("pomdp_file", "");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("path is required"));
  absl::StatusOr<std::unique_ptr<Model>> absent =
      MakeModel("pomdp_file", "path=/nonexistent/x.pomdp");
  EXPECT_EQ(absent.status().code(), absl::StatusCode::kNotFound);
  absl::StatusOr<std::unique_ptr<Model>> sampler =
      MakeModel("pomdp_file", absl::StrCat("path=", ModelPath("tiger.95.pomdp"), ",sampler=x"));
  EXPECT_THAT(std::string(sampler.status().message()), HasSubstr("alias or cumulative"));
}

}  // namespace
}  // namespace pomcpe
