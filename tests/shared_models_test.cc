// Copyright 2026 The pomcpe Authors.
//
// SharedModels: requests that name the same model get one instance, a file
// that changed is a new model, and nothing outlives its last holder.

#include "server/shared_models.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/tiger_file.h"

namespace pomcpe {
namespace {

namespace fs = std::filesystem;

using testing_files::ReadText;
using testing_files::TigerWithDiscount;

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

class SharedModelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pomcpe-shared-models-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    tiger_text_ = ReadText(std::string(POMCPE_MODELS_DIR) + "/tiger.95.pomdp");
    WriteText(dir_ / "tiger.pomdp", tiger_text_);
    ModelSourceOptions options;
    options.models_dir = dir_.string();
    models_ = std::make_unique<SharedModels>(options);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::shared_ptr<const Model> Load(const std::string& domain, const std::string& params,
                                    const std::string& text = "",
                                    std::string* sha256 = nullptr) {
    absl::StatusOr<std::shared_ptr<const Model>> model =
        models_->Load(domain, params, text, nullptr, sha256);
    EXPECT_TRUE(model.ok()) << model.status();
    return model.ok() ? *model : nullptr;
  }

  fs::path dir_;
  std::string tiger_text_;
  std::unique_ptr<SharedModels> models_;
};

TEST_F(SharedModelsTest, TheSameDomainAndParametersGetOneInstance) {
  std::shared_ptr<const Model> a = Load("long_hallway", "k1=1,k2=1");
  std::shared_ptr<const Model> b = Load("long_hallway", "k1=1,k2=1");
  std::shared_ptr<const Model> other = Load("long_hallway", "k1=2,k2=2");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), other.get());
  EXPECT_EQ(models_->live(), 2);
}

TEST_F(SharedModelsTest, AFileAndTheSameTextInlineAreOneModel) {
  std::string sha256;
  std::shared_ptr<const Model> file = Load("pomdp_file", "path=tiger.pomdp", "", &sha256);
  std::shared_ptr<const Model> inline_text = Load("pomdp_file", "", tiger_text_, &sha256);
  ASSERT_NE(file, nullptr);
  EXPECT_EQ(file.get(), inline_text.get());
  EXPECT_EQ(sha256, "") << "inline text has no file to check on restore";
}

TEST_F(SharedModelsTest, AFileThatChangedIsANewModelAndTheOldOneStaysWithItsHolders) {
  std::string before_sha, after_sha;
  std::shared_ptr<const Model> before = Load("pomdp_file", "path=tiger.pomdp", "", &before_sha);
  ASSERT_NE(before, nullptr);
  const std::string changed = TigerWithDiscount("0.75");
  ASSERT_FALSE(changed.empty());
  WriteText(dir_ / "tiger.pomdp", changed);
  std::shared_ptr<const Model> after = Load("pomdp_file", "path=tiger.pomdp", "", &after_sha);
  ASSERT_NE(after, nullptr);
  EXPECT_NE(before.get(), after.get());
  EXPECT_NE(before_sha, after_sha);
  EXPECT_DOUBLE_EQ(before->discount(), 0.95);
  EXPECT_DOUBLE_EQ(after->discount(), 0.75);
}

TEST_F(SharedModelsTest, AModelNoOneHoldsIsForgottenAndBuiltAgain) {
  std::weak_ptr<const Model> first = Load("tiger", "");
  EXPECT_TRUE(first.expired()) << "the cache must not keep a model alive";
  EXPECT_EQ(models_->live(), 0);
  std::shared_ptr<const Model> again = Load("tiger", "");
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(models_->live(), 1);
}

TEST_F(SharedModelsTest, ErrorsAreLoadModelsAndNothingIsKept) {
  absl::StatusOr<std::shared_ptr<const Model>> unknown = models_->Load("no_such_domain", "", "");
  EXPECT_FALSE(unknown.ok());
  absl::StatusOr<std::shared_ptr<const Model>> outside =
      models_->Load("pomdp_file", "path=../tiger.pomdp", "");
  EXPECT_EQ(outside.status().code(), absl::StatusCode::kPermissionDenied);
  absl::StatusOr<std::shared_ptr<const Model>> broken =
      models_->Load("pomdp_file", "", "discount: 0.95\nstates: 2\n");
  EXPECT_EQ(broken.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(broken.status().message()), ::testing::HasSubstr("<model_text>"));
  EXPECT_EQ(models_->live(), 0);
}

TEST_F(SharedModelsTest, CallersAtOnceAllGetTheInstanceKeptFirst) {
  constexpr int kCallers = 4;
  std::vector<std::shared_ptr<const Model>> got(kCallers);
  std::vector<std::thread> callers;
  for (int i = 0; i < kCallers; ++i) {
    callers.emplace_back([&, i] { got[i] = *models_->Load("pomdp_file", "", tiger_text_); });
  }
  for (std::thread& t : callers) t.join();
  for (int i = 1; i < kCallers; ++i) EXPECT_EQ(got[i].get(), got[0].get());
  EXPECT_EQ(models_->live(), 1);
}

}  // namespace
}  // namespace pomcpe
