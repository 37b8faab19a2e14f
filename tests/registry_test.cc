// Copyright 2026 The pomcpe Authors.

#include "domains/registry.h"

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
