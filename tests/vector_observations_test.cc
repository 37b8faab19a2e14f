// Copyright 2026 The pomcpe Authors.
//
// A domain with vector observations (the Light Dark plugin) through a real
// pomcpe-server process with a SQLite session store: DescribeDomain says
// the kind, Plan searches a widened tree that GetTree shows, Advance takes
// observation_values (and refuses the other forms and wrong shapes), a
// retried step with the same values is answered without being applied
// again, and a server killed with SIGKILL restores the session, values and
// all.

#include <signal.h>

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "pomcpe/client/connection.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "tests/local_process.h"
#include "tests/test_client.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;

constexpr int kRight1 = 3;

class VectorObservations : public ::testing::Test {
 protected:
  void SetUp() override {
    flags_ = {"--state_dir=" + (dir_ / "state"), std::string("--domain_plugins=") +
                                                      LIGHT_DARK_PLUGIN};
    std::string error;
    ASSERT_TRUE(server_.Start(std::string(POMCPE_BIN_DIR) + "/pomcpe-server", flags_,
                              dir_ / "log1", &error))
        << error;
  }

  grpc::Status Advance(Client& client, const v1::Session& s, const v1::AdvanceRequest& base,
                       int step, v1::AdvanceResponse* response) {
    v1::AdvanceRequest request = base;
    request.set_session_id(s.session_id());
    request.set_step(step);
    return client->Advance(client.Context(s.session_token()).get(), request, response);
  }

  static v1::AdvanceRequest Values(int action, std::vector<double> values) {
    v1::AdvanceRequest request;
    request.set_action_index(action);
    for (double v : values) request.mutable_observation_values()->add_values(v);
    return request;
  }

  TempDir dir_;
  std::vector<std::string> flags_;
  ServerProcess server_;
};

TEST_F(VectorObservations, TheWholeSessionTakesAndKeepsObservationValues) {
  Client client(server_.address());
  v1::DescribeDomainRequest describe;
  describe.set_domain("light_dark");
  v1::DomainDescription description;
  ASSERT_TRUE(client->DescribeDomain(client.Context().get(), describe, &description).ok());
  EXPECT_EQ(description.observation_dimensions(), 1);
  EXPECT_EQ(description.num_observations(), 0);
  EXPECT_EQ(description.observation_names_size(), 0);

  v1::CreateSessionRequest create;
  create.set_domain("light_dark");
  create.mutable_planner()->set_seed(5);
  create.mutable_planner()->set_particles(500);
  v1::Session session;
  ASSERT_TRUE(client->CreateSession(client.Context().get(), create, &session).ok());
  EXPECT_EQ(session.planner().k_observation(), 5);
  EXPECT_NEAR(session.planner().alpha_observation(), 1.0 / 15, 1e-15);

  v1::PlanRequest plan;
  plan.set_session_id(session.session_id());
  plan.set_max_simulations(3000);
  v1::PlanResponse planned;
  ASSERT_TRUE(client->Plan(client.Context(session.session_token()).get(), plan, &planned).ok());
  EXPECT_EQ(planned.simulations(), 3000);

  // The tree widens: the root's actions have few children for their
  // visits, each weighted, and named by its observation's values.
  v1::GetTreeRequest tree_request;
  tree_request.set_session_id(session.session_id());
  tree_request.set_max_depth(2);
  tree_request.set_max_nodes(1000);
  v1::Tree tree;
  ASSERT_TRUE(
      client->GetTree(client.Context(session.session_token()).get(), tree_request, &tree).ok());
  int widened = 0;
  for (const v1::TreeNode& n : tree.nodes()) {
    if (n.kind() != v1::TreeNode::BELIEF || n.parent() < 0) continue;
    EXPECT_TRUE(n.widened());
    ASSERT_EQ(n.observation_values_size(), 1);
    EXPECT_EQ(n.index(), -1);
    EXPECT_THAT(n.name(), testing::StartsWith("("));
    EXPECT_GT(n.particles(), 0);
    EXPECT_LE(n.effective_particles(), n.particles() + 1e-9);
    if (tree.nodes(n.parent()).parent() == 0) ++widened;
  }
  EXPECT_GT(widened, 0);
  for (const v1::TreeNode& a : tree.nodes()) {
    if (a.kind() != v1::TreeNode::ACTION || a.parent() != 0) continue;
    int children = 0;
    for (const v1::TreeNode& n : tree.nodes()) children += n.parent() == a.id() ? 1 : 0;
    // k_o N^alpha_o + 1 at most: 5 * 3000^(1/15) = 8.5.
    EXPECT_LE(children, 9) << a.name() << " with " << a.visits() << " visits";
  }

  // The other forms and wrong shapes are refused, the session unchanged.
  v1::AdvanceResponse response;
  v1::AdvanceRequest by_index;
  by_index.set_action_index(kRight1);
  by_index.set_observation_index(0);
  grpc::Status refused = Advance(client, session, by_index, 0, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("give them as observation_values"));
  refused = Advance(client, session, Values(kRight1, {1, 2}), 0, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("must be 1 values, got 2"));
  refused = Advance(client, session, Values(kRight1, {INFINITY}), 0, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("must be finite"));

  // Observing 10 exactly: the agent is in the light.
  ASSERT_TRUE(Advance(client, session, Values(kRight1, {10.0}), 0, &response).ok());
  EXPECT_EQ(response.steps(), 1);
  ASSERT_GT(response.belief().top_size(), 0);
  EXPECT_EQ(response.belief().top(0).name(), "at 10");
  EXPECT_GT(response.belief().top(0).probability(), 0.99);
  // The same step again is answered, not applied; another value is not it.
  ASSERT_TRUE(Advance(client, session, Values(kRight1, {10.0}), 0, &response).ok());
  EXPECT_EQ(response.steps(), 1);
  refused = Advance(client, session, Values(kRight1, {10.5}), 0, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  ASSERT_TRUE(Advance(client, session, Values(kRight1, {11.0}), 1, &response).ok());
  EXPECT_EQ(response.steps(), 2);
  EXPECT_EQ(response.belief().top(0).name(), "at 11");

  // SIGKILL and a restart: the session is restored from the store.
  server_.Kill(SIGKILL);
  ServerProcess restarted;
  std::string error;
  ASSERT_TRUE(restarted.Start(std::string(POMCPE_BIN_DIR) + "/pomcpe-server", flags_,
                              dir_ / "log2", &error))
      << error;
  Client again(restarted.address());
  // The last step, with its values, is what the store holds: its retry is
  // answered; the step before it with other values is refused.
  ASSERT_TRUE(Advance(again, session, Values(kRight1, {11.0}), 1, &response).ok());
  EXPECT_EQ(response.steps(), 2);
  EXPECT_EQ(response.belief().top(0).name(), "at 11");
  refused = Advance(again, session, Values(kRight1, {11.5}), 1, &response);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  ASSERT_TRUE(again->Plan(again.Context(session.session_token()).get(), plan, &planned).ok());
  EXPECT_EQ(planned.simulations(), 3000);
}

}  // namespace
}  // namespace pomcpe
