// Copyright 2026 The pomcpe Authors.
//
// .pomdp models through the real server: inline text, files under
// --models_dir, and every way a request may try to leave that directory or
// pass the size limit.

#include <filesystem>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/service_fixture.h"
#include "tests/tiger_file.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

using testing_files::ReadText;
using testing_files::TigerWithDiscount;

class ServiceModelsTest : public ServerFixture {
 protected:
  void SetUp() override {
    // A models directory of our own: one real file, a symlink that stays
    // inside, and one that leads out.
    dir_ = fs::temp_directory_path() / ("pomcpe-models-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "sub");
    outside_ = fs::temp_directory_path() / ("pomcpe-outside-" + std::to_string(::getpid()));
    fs::create_directories(outside_);
    fs::copy_file(std::string(POMCPE_MODELS_DIR) + "/tiger.95.pomdp", dir_ / "sub" / "tiger.pomdp");
    fs::copy_file(std::string(POMCPE_MODELS_DIR) + "/tiger.95.pomdp", outside_ / "secret.pomdp");
    fs::create_symlink(dir_ / "sub" / "tiger.pomdp", dir_ / "inside.pomdp");
    fs::create_symlink(outside_ / "secret.pomdp", dir_ / "escape.pomdp");
    ServiceLimits limits;
    limits.models.models_dir = dir_.string();
    limits.models.max_model_bytes = 64 << 10;
    Start(limits);
  }
  void TearDown() override {
    ServerFixture::TearDown();
    fs::remove_all(dir_);
    fs::remove_all(outside_);
  }

  grpc::Status Create(const std::string& params, const std::string& text, v1::Session* out) {
    v1::CreateSessionRequest request;
    request.set_domain("pomdp_file");
    request.set_params(params);
    request.set_model_text(text);
    request.mutable_planner()->set_seed(3);
    grpc::Status s = stub_->CreateSession(Context().get(), request, out);
    if (s.ok()) Remember(*out);
    return s;
  }

  fs::path dir_, outside_;
};

TEST_F(ServiceModelsTest, InlineModelPlansAdvancesByNameAndDescribesItsNames) {
  v1::Session session;
  grpc::Status s = Create("", ReadText(std::string(POMCPE_MODELS_DIR) + "/tiger.95.pomdp"),
                          &session);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(session.domain().num_states(), 2);
  EXPECT_THAT(session.domain().state_names(), ::testing::ElementsAre("tiger-left", "tiger-right"));
  EXPECT_THAT(session.domain().action_names(),
              ::testing::ElementsAre("listen", "open-left", "open-right"));
  EXPECT_DOUBLE_EQ(session.domain().discount(), 0.95);
  EXPECT_FALSE(session.domain().episodic());

  v1::PlanRequest plan;
  plan.set_session_id(session.session_id());
  plan.set_max_simulations(2000);
  v1::PlanResponse planned;
  ASSERT_TRUE(stub_->Plan(Context().get(), plan, &planned).ok());
  EXPECT_EQ(planned.best_action_name(), "listen");  // at 50/50 opening loses 45 on average

  v1::AdvanceRequest advance;
  advance.set_session_id(session.session_id());
  advance.set_action_name("listen");
  advance.set_observation_name("tiger-left");
  v1::AdvanceResponse advanced;
  s = stub_->Advance(Context().get(), advance, &advanced);
  EXPECT_TRUE(s.ok()) << s.error_message();
}

TEST_F(ServiceModelsTest, FileUnderModelsDirAndASymlinkThatStaysInsideLoad) {
  v1::Session session;
  grpc::Status s = Create("path=sub/tiger.pomdp", "", &session);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(session.domain().params(), "path=sub/tiger.pomdp");  // no server paths echoed
  s = Create("path=inside.pomdp,rollout=random,sampler=cumulative", "", &session);
  EXPECT_TRUE(s.ok()) << s.error_message();
  v1::DescribeDomainRequest describe;
  describe.set_domain("pomdp_file");
  describe.set_params("path=sub/tiger.pomdp");
  v1::DomainDescription description;
  s = stub_->DescribeDomain(Context().get(), describe, &description);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(description.observation_names(1), "tiger-right");
}

TEST_F(ServiceModelsTest, ASessionValuesLeavesByTheBeliefBoundWhenAskedAndSaysWhyNot) {
  // tiger.95 with leaf_value=belief_bound: the session echoes it, and its
  // first recommendation is to listen. A model with discount 1 has no such
  // bound: refused, naming the option and the reason.
  v1::CreateSessionRequest request;
  request.set_domain("pomdp_file");
  request.set_params("path=sub/tiger.pomdp");
  request.mutable_planner()->set_leaf_value("belief_bound");
  v1::Session session;
  grpc::Status s = stub_->CreateSession(Context().get(), request, &session);
  ASSERT_TRUE(s.ok()) << s.error_message();
  Remember(session);
  EXPECT_EQ(session.planner().leaf_value(), "belief_bound");
  v1::PlanRequest plan;
  plan.set_session_id(session.session_id());
  plan.set_max_simulations(2000);
  v1::PlanResponse planned;
  ASSERT_TRUE(stub_->Plan(Context().get(), plan, &planned).ok());
  EXPECT_EQ(planned.best_action_name(), "listen");

  const std::string undiscounted = TigerWithDiscount("1.0");
  ASSERT_FALSE(undiscounted.empty());
  request.set_params("");
  request.set_model_text(undiscounted);
  s = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("leaf_value belief_bound: the belief bound needs a "
                                           "discount in (0, 1), got 1"));
  request.mutable_planner()->set_leaf_value("exact");
  s = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(),
              HasSubstr("unknown leaf_value 'exact'; allowed: auto, rollout, belief_bound"));

  // "auto" takes the bound where it can be built and rollouts where not, and
  // the echo says which (with the recommendation that goes with it).
  request.mutable_planner()->set_leaf_value("auto");
  s = stub_->CreateSession(Context().get(), request, &session);
  ASSERT_TRUE(s.ok()) << s.error_message();
  Remember(session);
  EXPECT_EQ(session.planner().leaf_value(), "rollout");
  EXPECT_EQ(session.planner().recommendation(), "visits");
  request.set_model_text("");
  request.set_params("path=sub/tiger.pomdp");
  s = stub_->CreateSession(Context().get(), request, &session);
  ASSERT_TRUE(s.ok()) << s.error_message();
  Remember(session);
  EXPECT_EQ(session.planner().leaf_value(), "belief_bound");
  EXPECT_EQ(session.planner().recommendation(), "q");
}

TEST_F(ServiceModelsTest, AFileThatChangesIsANewModelForNewSessionsOnly) {
  // Sessions of one file share its model (server/shared_models.h); a session
  // created after the file changed gets the new text, and the one created
  // before keeps planning on the old.
  v1::Session before, twin;
  ASSERT_TRUE(Create("path=sub/tiger.pomdp", "", &before).ok());
  ASSERT_TRUE(Create("path=sub/tiger.pomdp", "", &twin).ok());
  EXPECT_DOUBLE_EQ(twin.domain().discount(), 0.95);
  const std::string changed = TigerWithDiscount("0.75");
  ASSERT_FALSE(changed.empty());
  std::ofstream(dir_ / "sub" / "tiger.pomdp", std::ios::trunc) << changed;
  v1::Session after;
  grpc::Status s = Create("path=sub/tiger.pomdp", "", &after);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_DOUBLE_EQ(after.domain().discount(), 0.75);
  for (const v1::Session* session : {&before, &after}) {
    v1::PlanRequest plan;
    plan.set_session_id(session->session_id());
    plan.set_max_simulations(500);
    v1::PlanResponse planned;
    s = stub_->Plan(Context().get(), plan, &planned);
    EXPECT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(planned.simulations(), 500);
  }
  // The session made before the change plans on the old model, which its
  // twin still shares; the new one has the new model.
  auto model_of = [&](const v1::Session& session) {
    absl::StatusOr<std::shared_ptr<Session>> found =
        server_.service->sessions().Find(session.session_id());
    EXPECT_TRUE(found.ok()) << found.status();
    return found.ok() ? (*found)->model : nullptr;
  };
  ASSERT_NE(model_of(before), nullptr);
  ASSERT_NE(model_of(after), nullptr);
  EXPECT_DOUBLE_EQ(model_of(before)->discount(), 0.95);
  EXPECT_EQ(model_of(before), model_of(twin));
  EXPECT_DOUBLE_EQ(model_of(after)->discount(), 0.75);
  EXPECT_NE(model_of(before), model_of(after));
}

TEST_F(ServiceModelsTest, PathsOutsideModelsDirAreRefused) {
  v1::Session session;
  for (const std::string& params :
       {"path=../pomcpe-outside-" + std::to_string(::getpid()) + "/secret.pomdp",
        "path=" + (outside_ / "secret.pomdp").string(), std::string("path=escape.pomdp"),
        std::string("path=sub/../../x.pomdp")}) {
    SCOPED_TRACE(params);
    grpc::Status s = Create(params, "", &session);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED) << s.error_message();
  }
  grpc::Status missing = Create("path=nothing.pomdp", "", &session);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(server_.service->sessions().size(), 0u);
}

TEST_F(ServiceModelsTest, WithoutModelsDirNoFileIsOpened) {
  Start(ServiceLimits());
  v1::Session session;
  grpc::Status s = Create("path=sub/tiger.pomdp", "", &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(s.error_message(), HasSubstr("--models_dir"));
}

TEST_F(ServiceModelsTest, OversizedMalformedOrMisdirectedInlineModelsAreRefused) {
  v1::Session session;
  grpc::Status s = Create("", std::string(65 << 10, '#'), &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(s.error_message(), HasSubstr("--max_model_bytes"));

  s = Create("", "discount: 0.9\nvalues: reward\nstates: 2\nactions: 1\nobservations: 1\n"
                 "T: 0 : 0 : 1 2.0\n",
             &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("<model_text>:6:14: probability 2.0 is greater than 1"));

  s = Create("path=sub/tiger.pomdp", "discount: 0.9", &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("not both"));

  // A request beyond gRPC's message limit (which follows --max_model_bytes,
  // at least 4 MiB) is refused by gRPC before the service sees it.
  s = Create("", std::string(6 << 20, '#'), &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();

  v1::CreateSessionRequest request;
  request.set_domain("tiger");
  request.set_model_text("discount: 0.9");
  s = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(server_.service->sessions().size(), 0u);
}

}  // namespace
}  // namespace pomcpe
