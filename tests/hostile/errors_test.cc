// Copyright 2026 The pomcpe Authors.
//
// Hostile clients, errors: an error names what was wrong without echoing
// unbounded client text, without showing where the server keeps its files,
// and without letting client text forge a line of the server's log; values
// the planner cannot sum are refused where they are written.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "google/protobuf/util/time_util.h"
#include "gtest/gtest.h"
#include "tests/hostile/hostile_server.h"

namespace pomcpe {
namespace hostile {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kLong(16384, 'x');

// The call's error is the service's own: its code (not gRPC's refusal of
// an oversized answer), short, and saying how long the text was.
void ExpectShortRefusal(const grpc::Status& status, grpc::StatusCode code) {
  EXPECT_EQ(status.error_code(), code) << status.error_message().substr(0, 200);
  EXPECT_LT(status.error_message().size(), 600u);
  EXPECT_THAT(status.error_message(), HasSubstr("(cut; 16384 bytes)"));
}

TEST(HostileErrors, LongClientTextComesBackQuotedShortAndEscaped) {
  HostileServer server;
  server.Start({});
  v1::Session session;
  v1::CreateSessionRequest request;
  request.set_domain(kLong);
  ExpectShortRefusal(server.stub().CreateSession(server.Context().get(), request, &session),
                     grpc::StatusCode::NOT_FOUND);
  request.set_domain("tiger");
  request.set_params(kLong + "=1");
  ExpectShortRefusal(server.stub().CreateSession(server.Context().get(), request, &session),
                     grpc::StatusCode::INVALID_ARGUMENT);
  request.set_params("");
  for (const char* field : {"variant", "recommendation", "entropy_decay", "parallel_search"}) {
    SCOPED_TRACE(field);
    v1::CreateSessionRequest bad = request;
    v1::PlannerConfig* planner = bad.mutable_planner();
    const auto* descriptor = planner->GetDescriptor()->FindFieldByName(field);
    ASSERT_NE(descriptor, nullptr);
    planner->GetReflection()->SetString(planner, descriptor, kLong);
    ExpectShortRefusal(server.stub().CreateSession(server.Context().get(), bad, &session),
                       grpc::StatusCode::INVALID_ARGUMENT);
  }
  const v1::Session tiger = server.Create(request);
  v1::PlanRequest plan;
  plan.set_session_id(kLong);
  plan.set_max_simulations(10);
  v1::PlanResponse planned;
  ExpectShortRefusal(server.stub().Plan(server.Context().get(), plan, &planned),
                     grpc::StatusCode::NOT_FOUND);
  v1::AdvanceRequest advance;
  advance.set_session_id(tiger.session_id());
  advance.set_action_name(kLong);
  advance.set_observation_name("tiger_left");
  v1::AdvanceResponse advanced;
  ExpectShortRefusal(server.stub().Advance(server.Context().get(), advance, &advanced),
                     grpc::StatusCode::INVALID_ARGUMENT);
  advance.set_action_name("listen");
  advance.set_observation_name(kLong);
  ExpectShortRefusal(server.stub().Advance(server.Context().get(), advance, &advanced),
                     grpc::StatusCode::INVALID_ARGUMENT);
}

// Whatever a refusal echoes of what the client sent, and however its
// message was built, it reaches the client as the service's own error:
// its code, not gRPC's refusal of an oversized header, and short.
void ExpectBoundedRefusal(const grpc::Status& status, grpc::StatusCode code) {
  EXPECT_EQ(status.error_code(), code) << status.error_message().substr(0, 200);
  EXPECT_LE(status.error_message().size(), 1200u) << status.error_message().substr(0, 200);
}

TEST(HostileErrors, EveryRefusalFitsWhatTheClientAcceptsWhateverTextItEchoes) {
  HostileServer server;
  server.Start({});
  v1::DescribeDomainRequest describe;
  v1::DomainDescription described;
  describe.set_domain("tiger");
  describe.set_params("accuracy=" + kLong);
  ExpectBoundedRefusal(server.stub().DescribeDomain(server.Context().get(), describe, &described),
                       grpc::StatusCode::INVALID_ARGUMENT);
  describe.set_params("rollout=" + kLong);
  ExpectBoundedRefusal(server.stub().DescribeDomain(server.Context().get(), describe, &described),
                       grpc::StatusCode::INVALID_ARGUMENT);
  // Inline .pomdp texts whose parse errors echo a long token: a keyword, a
  // state's name, a number, a value of discount.
  describe.set_domain("pomdp_file");
  describe.set_params("");
  const std::string head = "discount: 0.95\nvalues: reward\nstates: 2\nactions: 2\nobservations: 2\n";
  for (const std::string& text :
       {kLong + ": 1\n", head + "T: " + kLong + " : 0 : 0 1.0\n",
        "discount: " + std::string(8000, '9') + "\n", head + "start: " + kLong + "\n",
        "states: " + kLong + "\n"}) {
    SCOPED_TRACE(text.substr(0, 40));
    describe.set_model_text(text);
    ExpectBoundedRefusal(
        server.stub().DescribeDomain(server.Context().get(), describe, &described),
        grpc::StatusCode::INVALID_ARGUMENT);
    v1::CreateSessionRequest create;
    create.set_domain("pomdp_file");
    create.set_model_text(text);
    v1::Session session;
    ExpectBoundedRefusal(server.stub().CreateSession(server.Context().get(), create, &session),
                         grpc::StatusCode::INVALID_ARGUMENT);
  }
}

TEST(HostileErrors, ErrorsNameModelFilesAsTheClientDidNeverWhereTheServerKeepsThem) {
  HostileServer server;
  const std::string models = server.dir() / "models";
  std::filesystem::create_directories(models + "/sub");
  std::ofstream(models + "/broken.pomdp") << "discount: 0.9\nvalues: reward\nstates: 2\n"
                                             "actions: 1\nobservations: 1\nT: 0 uniform\nO: 0 : 0.7 0.3\n";
  std::filesystem::create_symlink("/etc/hostname", models + "/outside.pomdp");
  server.Start({"--models_dir=" + models});
  struct Case {
    std::string path;
    grpc::StatusCode code;
    std::string named;  // what the message says instead of a server path
  };
  const std::vector<Case> cases = {
      {"broken.pomdp", grpc::StatusCode::INVALID_ARGUMENT, "broken.pomdp:7:"},
      {"missing.pomdp", grpc::StatusCode::NOT_FOUND, "'missing.pomdp'"},
      {"outside.pomdp", grpc::StatusCode::PERMISSION_DENIED, "'outside.pomdp'"},
      {"../state/sessions.db", grpc::StatusCode::PERMISSION_DENIED, "'..'"},
      {server.dir() / "models/broken.pomdp", grpc::StatusCode::PERMISSION_DENIED, "relative"},
      {"sub", grpc::StatusCode::INVALID_ARGUMENT, "'sub' is not a regular file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    v1::CreateSessionRequest request;
    request.set_domain("pomdp_file");
    request.set_params("path=" + c.path);
    v1::Session session;
    const grpc::Status status =
        server.stub().CreateSession(server.Context().get(), request, &session);
    EXPECT_EQ(status.error_code(), c.code) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.named));
    if (c.path[0] != '/') {
      EXPECT_THAT(status.error_message(), Not(HasSubstr(server.dir().path())));
    }
    EXPECT_THAT(status.error_message(), Not(HasSubstr("/etc/hostname")));
  }
}

TEST(HostileErrors, NoClientTextForgesALineOfTheServersLog) {
  HostileServer server;
  server.Start({"--v=1"});
  const std::string forged = "x\nrpc method=Forged session=- code=0 duration_ms=1.0\n";
  v1::PlanRequest plan;
  plan.set_session_id(forged);
  plan.set_max_simulations(1);
  v1::PlanResponse planned;
  EXPECT_FALSE(server.stub().Plan(server.Context().get(), plan, &planned).ok());
  v1::CreateSessionRequest request;
  request.set_domain(forged);
  v1::Session session;
  EXPECT_FALSE(server.stub().CreateSession(server.Context().get(), request, &session).ok());
  request.set_domain("tiger");
  request.set_params("k=" + forged);
  EXPECT_FALSE(server.stub().CreateSession(server.Context().get(), request, &session).ok());
  const std::string log = server.Log();
  EXPECT_THAT(log, HasSubstr("method=Plan"));
  EXPECT_THAT(log, Not(HasSubstr("\nrpc method=Forged")));
}

TEST(HostileErrors, ValuesThePlannerCannotSumAreRefusedWhereTheyAreWritten) {
  HostileServer server;
  server.Start({});
  const std::string body = Preamble(2, 1, 1) + "T: 0 identity\nO: 0 : * : 0 1\n";
  struct Case {
    std::string text;
    std::string where;  // <model_text>:LINE:COLUMN
  };
  const std::vector<Case> cases = {
      {body + "R: 0 : 0 : * : * 1e308\n", "<model_text>:8:18:"},
      {body + "R: 0 : * : * : * -1e200\n", "<model_text>:8:18:"},
      {body + "R: 0 : 0 : 1 : 0 inf\n", "<model_text>:8:"},
      {body + "R: 0 : 0 : 1 : 0 nan\n", "<model_text>:8:"},
      {body + "R: 0 : 0 : 1 : 0 1e999\n", "<model_text>:8:"},
      {Preamble(2, 1, 1) + "T: 0 : 0 : 1 1e999\n", "<model_text>:6:"},
      {"discount: nan\n" + body.substr(body.find('\n') + 1), "<model_text>:1:"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    v1::Session session;
    const grpc::Status status =
        server.stub().CreateSession(server.Context().get(), InlineModel(c.text), &session);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr(c.where));
  }
  // Planner weights likewise: infinite, not a number, or past 1e102.
  for (double c : {std::numeric_limits<double>::infinity(), std::nan(""), 1e200, -1.0}) {
    SCOPED_TRACE(c);
    v1::CreateSessionRequest request;
    request.set_domain("tiger");
    request.mutable_planner()->set_c(c);
    v1::Session session;
    const grpc::Status status =
        server.stub().CreateSession(server.Context().get(), request, &session);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr("c must be"));
  }
}

}  // namespace
}  // namespace hostile
}  // namespace pomcpe
