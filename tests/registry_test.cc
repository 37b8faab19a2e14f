// Copyright 2026 The pomcpe Authors.

#include "domains/registry.h"

#include <string>
#include <utility>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

TEST(Registry, MakesEveryBuiltinDomainByNameWithDefaults) {
  for (const DomainInfo& info : BuiltinDomains()) {
    if (info.name == "pomdp_file") continue;  // needs path=; tests/pomdp_model_test.cc
    auto model = MakeModel(info.name, "");
    ASSERT_TRUE(model.ok()) << model.status();
    EXPECT_EQ((*model)->name(), info.name);
  }
  EXPECT_EQ((*MakeModel("rocksample", "n=11, k=11"))->num_actions(), 16);
  EXPECT_EQ((*MakeModel("long_hallway", "k1=2,k2=2,start=E"))->num_states(), 104);
}

TEST(Registry, UnknownDomainIsNotFoundAndListsTheAvailableOnes) {
  auto model = MakeModel("hallway9", "");
  EXPECT_EQ(model.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(model.status().message(), HasSubstr("long_hallway, tiger, rocksample"));
}

TEST(Registry, UnknownParameterNamesTheAllowedOnes) {
  auto model = MakeModel("long_hallway", "k3=1");
  EXPECT_EQ(model.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(model.status().message(), HasSubstr("'k3'"));
  EXPECT_THAT(model.status().message(), HasSubstr("k1, k2, start"));
}

TEST(Registry, BadValuesSayWhatIsAllowed) {
  EXPECT_THAT(MakeModel("long_hallway", "k1=x").status().message(), HasSubstr("integer"));
  EXPECT_THAT(MakeModel("long_hallway", "start=Q").status().message(), HasSubstr("A or E"));
  EXPECT_THAT(MakeModel("rocksample", "n=99").status().message(), HasSubstr("[1, 15]"));
  EXPECT_THAT(MakeModel("tiger", "accuracy=2").status().message(), HasSubstr("[0.5, 1]"));
  EXPECT_THAT(MakeModel("rocksample", "rollout=smart").status().message(),
              HasSubstr("preferred or random"));
}

TEST(Registry, RockSampleRolloutParameterTurnsThePreferredActionsOff) {
  EXPECT_TRUE((*MakeModel("rocksample", ""))->has_rollout_policy());
  EXPECT_TRUE((*MakeModel("rocksample", "rollout=preferred"))->has_rollout_policy());
  EXPECT_FALSE((*MakeModel("rocksample", "n=7,k=8,rollout=random"))->has_rollout_policy());
}

// Model::Rollout's overrides (RunRollout on the final class, Step inlined)
// against the same template on the base class, where every call goes
// through the vtable: the same returns, the same Step count and the same
// generator state after, rollout by rollout.
TEST(Registry, EachDomainsRolloutIsTheStepByStepRolloutBitForBit) {
  const std::string models = POMCPE_MODELS_DIR;
  const std::pair<const char*, std::string> domains[] = {
      {"tiger", ""},
      {"long_hallway", "k1=2,k2=2"},
      {"rocksample", "n=7,k=8"},
      {"rocksample", "n=7,k=8,rollout=random"},
      {"rocksample", "n=15,k=15,rollout=random"},
      {"pomdp_file", "path=" + models + "/tiger.95.pomdp"},
      {"pomdp_file", "path=" + models + "/hallway.pomdp,rollout=random"},
  };
  for (const auto& [name, params] : domains) {
    auto made = MakeModel(name, params);
    ASSERT_TRUE(made.ok()) << name << " " << params << ": " << made.status();
    const Model& model = **made;
    Rng sampler(5), inlined(9), virtual_calls(9);
    int64_t steps = 0;
    for (int i = 0; i < 300; ++i) {
      const State s = model.SampleInitialState(sampler);
      const int max_steps = 1 + i % 90;
      const Model::RolloutReturn got =
          model.Rollout(s, model.InitialMemory(), max_steps, model.discount(), inlined);
      const Model::RolloutReturn want = RunRollout<Model>(
          model, s, model.InitialMemory(), max_steps, model.discount(), virtual_calls);
      ASSERT_EQ(got.value, want.value) << name << " " << params << " rollout " << i;
      ASSERT_EQ(got.steps, want.steps) << name << " " << params << " rollout " << i;
      ASSERT_LE(got.steps, max_steps);
      ASSERT_TRUE(inlined == virtual_calls) << name << " " << params << " rollout " << i;
      steps += got.steps;
    }
    EXPECT_GT(steps, 300) << name << " " << params;  // more than one step per rollout
  }
}

TEST(Registry, ParamParserRejectsMalformedLists) {
  EXPECT_FALSE(ParseDomainParams("k1").ok());
  EXPECT_FALSE(ParseDomainParams("=3").ok());
  EXPECT_THAT(ParseDomainParams("k1=1,k1=2").status().message(), HasSubstr("twice"));
  auto ok = ParseDomainParams(" k1 = 1 , start=E ,");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->at("k1"), "1");
  EXPECT_EQ(ok->at("start"), "E");
}

}  // namespace
}  // namespace pomcpe
