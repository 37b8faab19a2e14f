// Copyright 2026 The pomcpe Authors.
//
// The domain-plugin loader against real shared libraries (tests/plugins/):
// a good plugin's domains work everywhere a built-in one does, and each
// refusal happens at load, names the library, and says why.

#include "domains/plugins.h"

#include <cstdio>
#include <fstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "domains/registry.h"
#include "experiment/runner.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

bool Listed(const std::string& name) {
  for (const DomainInfo& d : AllDomains()) {
    if (d.name == name) return true;
  }
  return false;
}

TEST(Plugins, AGoodPluginsDomainsWorkWhereBuiltInOnesDo) {
  ASSERT_TRUE(LoadDomainPlugins(TEST_PLUGIN_good).ok());
  ASSERT_TRUE(Listed("test_counter"));
  ASSERT_TRUE(Listed("test_counter_b"));
  for (const DomainInfo& d : AllDomains()) {
    if (d.name != "test_counter") continue;
    EXPECT_EQ(d.plugin, TEST_PLUGIN_good);
    ASSERT_EQ(d.parameters.size(), 1u);
    EXPECT_EQ(d.parameters[0].name, "size");
    EXPECT_EQ(d.parameters[0].default_value, "5");
    EXPECT_THAT(d.parameters[0].description, HasSubstr("[2, 100]"));
  }
  // Loading the same library again adds nothing and refuses nothing.
  EXPECT_TRUE(LoadDomainPlugins(TEST_PLUGIN_good).ok());

  absl::StatusOr<std::unique_ptr<Model>> model = MakeModel("test_counter", "size=7");
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ((*model)->num_observations(), 7);
  EXPECT_EQ(MakeModel("test_counter", "").value()->num_observations(), 5);
  absl::StatusOr<std::unique_ptr<Model>> bad = MakeModel("test_counter", "size=1");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.status().message(), HasSubstr("size must be an integer in [2, 100], got '1'"));
  absl::StatusOr<std::unique_ptr<Model>> unknown = MakeModel("test_counter", "colour=red");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.status().message(), HasSubstr("unknown parameter 'colour'; allowed: size"));
  EXPECT_THAT(MakeModel("nope", "").status().message(), HasSubstr("test_counter"));

  // Planned in-process like any domain: walking up to the top pays.
  ExperimentConfig c;
  c.domain = "test_counter";
  c.params = "size=4";
  c.episodes = 4;
  c.sims_per_step = 300;
  c.max_steps = 10;
  absl::StatusOr<v1::ExperimentSummary> run = RunExperiment(c);
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_GT(run->mean_cumulative(), 5);
}

struct Refusal {
  const char* library;
  absl::StatusCode code;
  const char* says;
};

TEST(Plugins, EachBadPluginIsRefusedAtLoadSayingWhichAndWhy) {
  const std::string junk = ::testing::TempDir() + "/not_a_library.so";
  std::ofstream(junk) << "this is text, not ELF\n";
  // The test plugin claims the version after this program's.
  const std::string wrong_abi =
      absl::StrCat("built for plugin ABI version ", kDomainPluginAbiVersion + 1,
                   "; this program has version ", kDomainPluginAbiVersion);
  const Refusal refusals[] = {
      {"/nonexistent/plugin.so", absl::StatusCode::kNotFound, "no such file"},
      {junk.c_str(), absl::StatusCode::kFailedPrecondition, "cannot be loaded"},
      {TEST_PLUGIN_no_entry, absl::StatusCode::kFailedPrecondition,
       "has no entry point pomcpe_domain_plugin"},
      {TEST_PLUGIN_wrong_abi, absl::StatusCode::kFailedPrecondition,
       wrong_abi.c_str()},
      {TEST_PLUGIN_taken_name, absl::StatusCode::kAlreadyExists,
       "domain 'tiger' is already taken"},
      {TEST_PLUGIN_throwing_factory, absl::StatusCode::kFailedPrecondition,
       "threw: the simulator's licence file is missing"},
      {TEST_PLUGIN_bad_default, absl::StatusCode::kFailedPrecondition,
       "cannot be built with its default parameters: test_counter: parameter size must be an "
       "integer in [2, 100], got '1'"},
      {TEST_PLUGIN_bad_name, absl::StatusCode::kInvalidArgument,
       "domain name 'Test Counter' must be 1 to 64 lowercase letters, digits or '_'"},
      {TEST_PLUGIN_empty, absl::StatusCode::kFailedPrecondition, "registered no domain"},
  };
  const size_t before = AllDomains().size();
  for (const Refusal& r : refusals) {
    const absl::Status s = LoadDomainPlugins(r.library);
    EXPECT_EQ(s.code(), r.code) << r.library << ": " << s;
    EXPECT_THAT(s.message(), AllOf(HasSubstr(r.library), HasSubstr(r.says))) << s;
  }
  EXPECT_EQ(AllDomains().size(), before);
  std::remove(junk.c_str());
}

TEST(Plugins, TheFirstRefusalStopsALoadOfSeveral) {
  // CTest runs each test in a process of its own; run together, an earlier
  // test may have loaded the good plugin already.
  if (Listed("test_counter")) GTEST_SKIP() << "the good plugin is loaded already";
  const absl::Status s =
      LoadDomainPlugins(absl::StrCat(TEST_PLUGIN_taken_name, ",", TEST_PLUGIN_good));
  EXPECT_EQ(s.code(), absl::StatusCode::kAlreadyExists);
  EXPECT_FALSE(Listed("test_counter"));
}

}  // namespace
}  // namespace pomcpe
