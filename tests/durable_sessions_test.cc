// Copyright 2026 The pomcpe Authors.
//
// Sessions that outlive the process, through real pomcpe-server processes
// on loopback: a server SIGKILLed and restarted on its SQLite file, two
// replicas sharing a real redis-server (a step on one, the next on the
// other; racing Advances; Redis stopped and started under them), and
// corrupt records refused for their session alone.

#include <signal.h>
#include <sqlite3.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "pomcpe/client/connection.h"
#include "domains/registry.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "server/planner_config.h"
#include "tests/local_process.h"
#include "tests/test_client.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;

constexpr char kDomain[] = "long_hallway";
constexpr char kParams[] = "k1=1,k2=1";

std::string ServerBinary() { return std::string(POMCPE_BIN_DIR) + "/pomcpe-server"; }

v1::CreateSessionRequest Request() {
  v1::CreateSessionRequest request;
  request.set_domain(kDomain);
  request.set_params(kParams);
  request.mutable_planner()->set_seed(21);
  request.mutable_planner()->set_particles(400);
  return request;
}

v1::PlanRequest Sims(const std::string& id, int64_t n) {
  v1::PlanRequest plan;
  plan.set_session_id(id);
  plan.set_max_simulations(n);
  return plan;
}

// The world a client acts in: the same model, its own generator.
class World {
 public:
  World() : model_(*MakeModel(kDomain, kParams)), rng_(8), state_(model_->SampleInitialState(rng_)) {}
  int Act(int action) {
    const StepResult step = model_->Step(state_, action, rng_);
    state_ = step.next;
    return step.observation;
  }

 private:
  std::unique_ptr<Model> model_;
  Rng rng_;
  State state_;
};

grpc::Status Advance(Client& client, const v1::Session& s, int action, int observation,
                     std::optional<int> step, v1::AdvanceResponse* response) {
  v1::AdvanceRequest request;
  request.set_session_id(s.session_id());
  request.set_action_index(action);
  request.set_observation_index(observation);
  if (step.has_value()) request.set_step(*step);
  return client->Advance(client.Context(s.session_token()).get(), request, response);
}

v1::Belief Belief(Client& client, const v1::Session& s, grpc::Status* status = nullptr) {
  v1::GetBeliefRequest request;
  request.set_session_id(s.session_id());
  request.set_top_k(1000);
  v1::Belief belief;
  grpc::Status st = client->GetBelief(client.Context(s.session_token()).get(), request, &belief);
  if (status != nullptr) *status = st;
  else EXPECT_TRUE(st.ok()) << st.error_message();
  return belief;
}

void ExpectSameBelief(const v1::Belief& a, const v1::Belief& b) {
  EXPECT_EQ(a.particles(), b.particles());
  EXPECT_EQ(a.distinct_states(), b.distinct_states());
  EXPECT_EQ(a.entropy(), b.entropy());
  ASSERT_EQ(a.top_size(), b.top_size());
  for (int i = 0; i < a.top_size(); ++i) {
    EXPECT_EQ(a.top(i).state(), b.top(i).state());
    EXPECT_EQ(a.top(i).probability(), b.top(i).probability());
  }
}

// Plays `steps` steps: Plan (a simulation budget, so reproducible), act,
// Advance with the step. Returns the (action, observation) pairs.
std::vector<std::pair<int, int>> Play(Client& client, const v1::Session& s, World& world,
                                      int steps, int first_step = 0) {
  std::vector<std::pair<int, int>> history;
  for (int i = 0; i < steps; ++i) {
    v1::PlanResponse plan;
    grpc::Status st =
        client->Plan(client.Context(s.session_token()).get(), Sims(s.session_id(), 300), &plan);
    EXPECT_TRUE(st.ok()) << st.error_message();
    const int observation = world.Act(plan.best_action());
    v1::AdvanceResponse advanced;
    st = Advance(client, s, plan.best_action(), observation, first_step + i, &advanced);
    EXPECT_TRUE(st.ok()) << st.error_message();
    EXPECT_EQ(advanced.steps(), first_step + i + 1);
    history.emplace_back(plan.best_action(), observation);
  }
  return history;
}

// What an uninterrupted session makes of the same history: the same
// planner in this process, the same Plans and steps, then the tree dropped
// (a restored session has none), then a Plan of `sims` simulations.
PlanResult ExpectedPlanAfterRestore(const std::vector<std::pair<int, int>>& history, int sims) {
  std::shared_ptr<const Model> model(*MakeModel(kDomain, kParams));
  absl::StatusOr<PlannerOptions> options = OptionsFromConfig(Request().planner(), 1'000'000);
  options->max_nodes = 2'000'000;  // the server's default --max_nodes_per_session
  std::unique_ptr<Planner> planner = *Planner::Create(model, *options);
  Budget budget;
  for (const auto& [action, observation] : history) {
    budget.simulations = 300;
    EXPECT_EQ(planner->Plan(budget)->best_action, action);
    EXPECT_TRUE(planner->Advance(action, observation).ok());
  }
  planner->DiscardTree(history.size());
  budget.simulations = sims;
  return *planner->Plan(budget);
}

void ExpectPlan(const PlanResult& expected, const v1::PlanResponse& got) {
  EXPECT_EQ(got.best_action(), expected.best_action);
  EXPECT_EQ(got.simulations(), expected.simulations);
  ASSERT_EQ(got.actions_size(), static_cast<int>(expected.actions.size()));
  for (int i = 0; i < got.actions_size(); ++i) {
    EXPECT_EQ(got.actions(i).visits(), expected.actions[i].visits) << "action " << i;
    EXPECT_EQ(got.actions(i).q(), expected.actions[i].q) << "action " << i;
  }
}

TEST(SqliteStore, ASessionSurvivesSigkillWithItsBeliefTokenAndNextPlan) {
  TempDir dir;
  const std::vector<std::string> flags = {"--state_dir=" + (dir / "state")};
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(ServerBinary(), flags, dir / "log1", &error)) << error;
  Client client(server.address());
  v1::Session session, deleted;
  ASSERT_TRUE(client->CreateSession(client.Context("").get(), Request(), &session).ok());
  ASSERT_TRUE(client->CreateSession(client.Context("").get(), Request(), &deleted).ok());
  v1::DeleteSessionRequest del;
  del.set_session_id(deleted.session_id());
  v1::DeleteSessionResponse del_response;
  ASSERT_TRUE(client->DeleteSession(client.Context(deleted.session_token()).get(), del,
                                    &del_response).ok());
  World world;
  const std::vector<std::pair<int, int>> history = Play(client, session, world, 3);
  const v1::Belief before = Belief(client, session);
  EXPECT_TRUE(std::filesystem::exists(dir / "state/sessions.db"));

  server.Kill(SIGKILL);
  ServerProcess restarted;
  ASSERT_TRUE(restarted.Start(ServerBinary(), flags, dir / "log2", &error)) << error;
  Client again(restarted.address());

  // The token is still required, and still checked.
  v1::Belief ignored;
  v1::GetBeliefRequest ask;
  ask.set_session_id(session.session_id());
  EXPECT_EQ(again->GetBelief(again.Context("").get(), ask, &ignored).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(again->GetBelief(again.Context(deleted.session_token()).get(), ask, &ignored)
                .error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  ask.set_session_id("no-such-session");
  EXPECT_EQ(again->GetBelief(again.Context(session.session_token()).get(), ask, &ignored)
                .error_code(),
            grpc::StatusCode::NOT_FOUND);
  ask.set_session_id(deleted.session_id());
  EXPECT_EQ(again->GetBelief(again.Context(deleted.session_token()).get(), ask, &ignored)
                .error_code(),
            grpc::StatusCode::NOT_FOUND);

  ExpectSameBelief(before, Belief(again, session));
  v1::ListSessionsRequest list;
  v1::ListSessionsResponse listed;
  ASSERT_TRUE(again->ListSessions(again.Context(session.session_token()).get(), list, &listed).ok());
  ASSERT_EQ(listed.sessions_size(), 1);
  EXPECT_EQ(listed.sessions(0).steps(), 3);

  v1::PlanResponse plan;
  ASSERT_TRUE(again->Plan(again.Context(session.session_token()).get(),
                          Sims(session.session_id(), 2000), &plan).ok());
  ExpectPlan(ExpectedPlanAfterRestore(history, 2000), plan);

  // The episode goes on from step 3; a step the caller does not know of is refused.
  v1::AdvanceResponse advanced;
  grpc::Status wrong = Advance(again, session, plan.best_action(), 0, 7, &advanced);
  EXPECT_EQ(wrong.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(wrong.error_message().find("step 7"), std::string::npos) << wrong.error_message();
  EXPECT_NE(wrong.error_message().find("at step 3"), std::string::npos) << wrong.error_message();
  Play(again, session, world, 1, 3);
}

TEST(SqliteStore, ARetriedAdvanceAnswersAsTheFirstAndAppliesNothing) {
  TempDir dir;
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(ServerBinary(), {"--state_dir=" + (dir / "state")}, dir / "log",
                           &error)) << error;
  Client client(server.address());
  v1::Session s;
  ASSERT_TRUE(client->CreateSession(client.Context("").get(), Request(), &s).ok());
  World world;
  v1::PlanResponse plan;
  ASSERT_TRUE(client->Plan(client.Context(s.session_token()).get(), Sims(s.session_id(), 300),
                           &plan).ok());
  const int action = plan.best_action();
  const int observation = world.Act(action);
  v1::AdvanceResponse first, retry;
  ASSERT_TRUE(Advance(client, s, action, observation, 0, &first).ok());
  // The answer was lost; the client sends step 0 again, after another Plan.
  ASSERT_TRUE(client->Plan(client.Context(s.session_token()).get(), Sims(s.session_id(), 300),
                           &plan).ok());
  ASSERT_TRUE(Advance(client, s, action, observation, 0, &retry).ok());
  EXPECT_EQ(retry.steps(), 1);
  ExpectSameBelief(first.belief(), retry.belief());
  // Step 0 with another observation is not a retry.
  v1::AdvanceResponse refused;
  grpc::Status other = Advance(client, s, action, observation == 0 ? 1 : 0, 0, &refused);
  EXPECT_EQ(other.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << other.error_message();
  ExpectSameBelief(first.belief(), Belief(client, s));
}

TEST(SqliteStore, AtMaxSessionsTheLeastRecentlyUsedLeavesMemoryNotTheStore) {
  TempDir dir;
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(ServerBinary(), {"--state_dir=" + (dir / "state"), "--max_sessions=2"},
                           dir / "log", &error)) << error;
  Client client(server.address());
  std::vector<v1::Session> sessions(4);
  std::vector<World> worlds(4);  // each session's own
  for (size_t i = 0; i < sessions.size(); ++i) {
    ASSERT_TRUE(client->CreateSession(client.Context("").get(), Request(), &sessions[i]).ok());
    Play(client, sessions[i], worlds[i], 1);
  }
  // Every one of them is still there, with its step, two at a time in memory.
  for (size_t i = 0; i < sessions.size(); ++i) {
    const v1::Session& s = sessions[i];
    v1::ListSessionsRequest list;
    v1::ListSessionsResponse listed;
    ASSERT_TRUE(client->ListSessions(client.Context(s.session_token()).get(), list, &listed).ok());
    ASSERT_EQ(listed.sessions_size(), 1);
    EXPECT_EQ(listed.sessions(0).steps(), 1);
    Play(client, s, worlds[i], 1, 1);
  }
}

// Runs `sql` on the SQLite file at `path` (the server must not be running).
void Sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK)
      << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

TEST(SqliteStore, CorruptOrTruncatedRecordsAreRefusedForTheirSessionAlone) {
  TempDir dir;
  const std::vector<std::string> flags = {"--state_dir=" + (dir / "state")};
  ServerProcess server;
  std::string error;
  ASSERT_TRUE(server.Start(ServerBinary(), flags, dir / "log1", &error)) << error;
  Client client(server.address());
  v1::Session truncated, flipped, bad_spec, good;
  for (v1::Session* s : {&truncated, &flipped, &bad_spec, &good}) {
    ASSERT_TRUE(client->CreateSession(client.Context("").get(), Request(), s).ok());
  }
  World world;
  Play(client, good, world, 1);
  server.Kill(SIGKILL);
  const std::string db = dir / "state/sessions.db";
  // Cut at every length would be slow; these cut inside the payload, flip
  // one byte of it, and cut the spec.
  Sql(db, absl::StrCat("UPDATE pomcpe_sessions SET state = substr(state, 1, length(state) - 40) "
                       "WHERE id = '", truncated.session_id(), "'"));
  Sql(db, absl::StrCat("UPDATE pomcpe_sessions SET state = substr(state, 1, 30) || "
                       "CASE WHEN substr(state, 31, 1) = x'00' THEN x'01' ELSE x'00' END || substr(state, 32) "
                       "WHERE id = '", flipped.session_id(), "'"));
  Sql(db, absl::StrCat("UPDATE pomcpe_sessions SET spec = substr(spec, 1, 20) WHERE id = '",
                       bad_spec.session_id(), "'"));

  ServerProcess restarted;
  ASSERT_TRUE(restarted.Start(ServerBinary(), flags, dir / "log2", &error)) << error;
  Client again(restarted.address());
  for (const v1::Session* s : {&truncated, &flipped, &bad_spec}) {
    grpc::Status status;
    Belief(again, *s, &status);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::DATA_LOSS) << status.error_message();
    EXPECT_NE(status.error_message().find(s->session_id()), std::string::npos)
        << status.error_message();
    // Not where the server keeps its files: the log has that.
    EXPECT_EQ(status.error_message().find(dir.path()), std::string::npos)
        << status.error_message();
  }
  std::ifstream log(dir / "log2");
  std::stringstream logged;
  logged << log.rdbuf();
  EXPECT_NE(logged.str().find("the session store sqlite:"), std::string::npos);
  // The others work, and go on.
  Play(again, good, world, 1, 1);
}

// Two replicas on one Redis: what one applies the other continues from.
class RedisReplicas : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(redis_.Start()) << "redis-server did not start (scripts/setup installs it)";
    std::string error;
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(replicas_[i].Start(ServerBinary(), {"--session_store=" + redis_.url()},
                                     dir_ / absl::StrCat("replica", i), &error)) << error;
      clients_.push_back(std::make_unique<Client>(replicas_[i].address()));
    }
  }

  TempDir dir_;
  LocalRedis redis_;
  ServerProcess replicas_[2];
  std::vector<std::unique_ptr<Client>> clients_;
};

TEST_F(RedisReplicas, AStepOnOneReplicaIsContinuedOnTheOther) {
  Client& a = *clients_[0];
  Client& b = *clients_[1];
  v1::Session s;
  ASSERT_TRUE(a->CreateSession(a.Context("").get(), Request(), &s).ok());
  World world;
  std::vector<std::pair<int, int>> history = Play(a, s, world, 2);
  const v1::Belief on_a = Belief(a, s);
  ExpectSameBelief(on_a, Belief(b, s));  // b loads it from Redis
  v1::PlanResponse plan;
  ASSERT_TRUE(b->Plan(b.Context(s.session_token()).get(), Sims(s.session_id(), 2000), &plan).ok());
  ExpectPlan(ExpectedPlanAfterRestore(history, 2000), plan);
  // b takes a step; a notices by the version.
  const int observation = world.Act(plan.best_action());
  v1::AdvanceResponse advanced;
  ASSERT_TRUE(Advance(b, s, plan.best_action(), observation, 2, &advanced).ok());
  // a's copy is stale now; its next Advance finds that out by itself.
  const int seen = world.Act(0);  // wait
  v1::AdvanceResponse stale_step;
  ASSERT_TRUE(Advance(a, s, 0, seen, 3, &stale_step).ok());
  EXPECT_EQ(stale_step.steps(), 4);
  ExpectSameBelief(stale_step.belief(), Belief(b, s));
  Play(a, s, world, 1, 4);
  // A replica SIGKILLed loses nothing: the other goes on.
  replicas_[0].Kill(SIGKILL);
  Play(b, s, world, 1, 5);
}

TEST_F(RedisReplicas, OfTwoReplicasRacingOneStepExactlyOneAppliesIt) {
  Client& a = *clients_[0];
  Client& b = *clients_[1];
  for (int round = 0; round < 6; ++round) {
    v1::Session s;
    ASSERT_TRUE(a->CreateSession(a.Context("").get(), Request(), &s).ok());
    Belief(b, s);  // both replicas hold it
    // Same step, same action and observation: one applies it, the other
    // finds it applied and answers the same.
    const int action = 1;  // forward, from A facing north: one observation is possible
    const int observation = World().Act(action);
    std::vector<grpc::Status> status(2);
    std::vector<v1::AdvanceResponse> answer(2);
    std::thread ta([&] { status[0] = Advance(a, s, action, observation, 0, &answer[0]); });
    std::thread tb([&] { status[1] = Advance(b, s, action, observation, 0, &answer[1]); });
    ta.join();
    tb.join();
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(status[i].ok()) << i << ": " << status[i].error_message();
      EXPECT_EQ(answer[i].steps(), 1);
    }
    ExpectSameBelief(answer[0].belief(), answer[1].belief());
    // Different observations for the same step (Tiger's listen may hear
    // either side): one wins, the other is told.
    v1::CreateSessionRequest tiger = Request();
    tiger.set_domain("tiger");
    tiger.set_params("");
    v1::Session t;
    ASSERT_TRUE(a->CreateSession(a.Context("").get(), tiger, &t).ok());
    Belief(b, t);
    std::thread tc([&] { status[0] = Advance(a, t, 0, 0, 0, &answer[0]); });
    std::thread td([&] { status[1] = Advance(b, t, 0, 1, 0, &answer[1]); });
    tc.join();
    td.join();
    EXPECT_EQ(status[0].ok() + status[1].ok(), 1)
        << status[0].error_message() << " / " << status[1].error_message();
    const int loser = status[0].ok() ? 1 : 0;
    EXPECT_EQ(status[loser].error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    const int winner = 1 - loser;
    ExpectSameBelief(answer[winner].belief(), Belief(*clients_[loser], t));
  }
}

TEST_F(RedisReplicas, WhileRedisIsDownCallsFailUnavailableAndNothingDiverges) {
  Client& a = *clients_[0];
  v1::Session s;
  ASSERT_TRUE(a->CreateSession(a.Context("").get(), Request(), &s).ok());
  World world;
  Play(a, s, world, 1);
  const v1::Belief before = Belief(a, s);
  redis_.Stop();
  v1::AdvanceResponse advanced;
  grpc::Status down = Advance(a, s, 0, 0, 1, &advanced);
  EXPECT_EQ(down.error_code(), grpc::StatusCode::UNAVAILABLE) << down.error_message();
  // Named by its role: the client is not told where the store is.
  EXPECT_NE(down.error_message().find("the server's session store"), std::string::npos)
      << down.error_message();
  EXPECT_EQ(down.error_message().find(redis_.url()), std::string::npos) << down.error_message();
  v1::Session refused;
  EXPECT_EQ(a->CreateSession(a.Context("").get(), Request(), &refused).error_code(),
            grpc::StatusCode::UNAVAILABLE);
  grpc::Status belief;
  Belief(*clients_[1], s, &belief);
  EXPECT_EQ(belief.error_code(), grpc::StatusCode::UNAVAILABLE);
  ASSERT_TRUE(redis_.Start());
  // Back by itself: the failed step was never applied, anywhere.
  ExpectSameBelief(before, Belief(a, s));
  ExpectSameBelief(before, Belief(*clients_[1], s));
  Play(a, s, world, 1, 1);
}

TEST(RedisStore, TheServerAuthenticatesWithItsPasswordFile) {
  LocalRedis redis;
  redis.set_password("a password with spaces");
  ASSERT_TRUE(redis.Start());
  TempDir dir;
  std::ofstream(dir / "good") << "a password with spaces\n";
  std::ofstream(dir / "bad") << "not it\n";
  ServerProcess good, bad;
  std::string error;
  ASSERT_TRUE(good.Start(ServerBinary(),
                         {"--session_store=" + redis.url(),
                          "--session_store_password_file=" + (dir / "good")},
                         dir / "good.log", &error)) << error;
  ASSERT_TRUE(bad.Start(ServerBinary(),
                        {"--session_store=" + redis.url(),
                         "--session_store_password_file=" + (dir / "bad")},
                        dir / "bad.log", &error)) << error;
  Client ok(good.address()), refused(bad.address());
  v1::Session s;
  ASSERT_TRUE(ok->CreateSession(ok.Context("").get(), Request(), &s).ok());
  World world;
  Play(ok, s, world, 1);
  grpc::Status denied = refused->CreateSession(refused.Context("").get(), Request(), &s);
  EXPECT_EQ(denied.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_NE(denied.error_message().find("authentication failed"), std::string::npos)
      << denied.error_message();
}

}  // namespace
}  // namespace pomcpe
