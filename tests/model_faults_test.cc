// Copyright 2026 The pomcpe Authors.
//
// A model that throws (tests/plugins/faulty_plugin.cc, a real plugin loaded
// as the server loads one) on every path that calls a model: the planner on
// each engine, a real server (one thread, root trees, a shared tree,
// background searches, PlanStream, Advance, CreateSession, a restore from
// the store) and the experiment runner. Each throw is INTERNAL for its call,
// naming the domain and what(); the session is as it was; it works again once
// the model stops throwing; a bystander session never notices.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "domains/plugins.h"
#include "domains/registry.h"
#include "experiment/runner.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "port/model_fault.h"
#include "server/rpc_log.h"
#include "store/session_store.h"
#include "tests/service_fixture.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;
using ::testing::AllOf;
using ::testing::HasSubstr;

void LoadFaultyPlugin() {
  static const absl::Status loaded = LoadDomainPlugins(FAULTY_PLUGIN);
  ASSERT_TRUE(loaded.ok()) << loaded;
}

std::shared_ptr<const Model> Faulty(const std::string& params) {
  LoadFaultyPlugin();
  absl::StatusOr<std::unique_ptr<Model>> model = MakeModel("faulty_tiger", params);
  EXPECT_TRUE(model.ok()) << model.status();
  return model.ok() ? std::shared_ptr<const Model>(*std::move(model)) : nullptr;
}

struct Engine {
  const char* name;
  int threads;
  ParallelSearch parallel;
};
constexpr Engine kEngines[] = {{"one tree", 1, ParallelSearch::kRootTrees},
                               {"root trees", 2, ParallelSearch::kRootTrees},
                               {"shared tree", 2, ParallelSearch::kSharedTree}};

PlannerOptions Options(const Engine& engine) {
  PlannerOptions o;
  o.seed = 5;
  o.particles = 200;
  o.leaf_value = LeafValue::kRollout;
  o.search_threads = engine.threads;
  o.parallel_search = engine.parallel;
  return o;
}

Budget Sims(int64_t n) {
  Budget b;
  b.simulations = n;
  return b;
}

void ExpectSameBelief(const RootCheckpoint& before, const RootCheckpoint& after) {
  ASSERT_EQ(before.particles.size(), after.particles.size());
  for (size_t i = 0; i < before.particles.size(); ++i) {
    EXPECT_EQ(before.particles[i].state, after.particles[i].state);
    EXPECT_EQ(before.particles[i].count, after.particles[i].count);
  }
  EXPECT_EQ(before.memory, after.memory);
}

TEST(ModelFaults, APlanWhoseModelThrowsOnAnyThreadIsInternalAndKeepsTheBeliefOnEveryEngine) {
  for (const Engine& engine : kEngines) {
    SCOPED_TRACE(engine.name);
    // The 3000th step throws, on whichever thread makes it, and only it.
    auto model = Faulty(absl::StrCat("throw_in=step,after=3000,throws=1,instance=", engine.name));
    absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, Options(engine));
    ASSERT_TRUE(planner.ok()) << planner.status();
    const RootCheckpoint before = (*planner)->Checkpoint();
    const auto start = std::chrono::steady_clock::now();
    Budget long_search;
    long_search.time = absl::Seconds(30);
    absl::StatusOr<PlanResult> plan = (*planner)->Plan(long_search);
    ASSERT_EQ(plan.status().code(), absl::StatusCode::kInternal) << plan.status();
    EXPECT_THAT(plan.status().message(),
                AllOf(HasSubstr("a search threw std::runtime_error 'injected fault'"),
                      HasSubstr("the search tree was dropped")));
    EXPECT_TRUE(IsModelFault(plan.status()));
    // The search ended at the throw, on every thread, not at its 30 s.
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
    ExpectSameBelief(before, (*planner)->Checkpoint());
    EXPECT_EQ((*planner)->root_visits(), 0);
    // The model works again: so does the planner.
    absl::StatusOr<PlanResult> again = (*planner)->Plan(Sims(2000));
    ASSERT_TRUE(again.ok()) << again.status();
    EXPECT_GE(again->simulations, 2000);
    EXPECT_TRUE((*planner)->Advance(0, 1).ok());
  }
}

TEST(ModelFaults, APreparedStepWhoseModelThrowsChangesNothingOnEveryEngine) {
  for (const Engine& engine : kEngines) {
    SCOPED_TRACE(engine.name);
    // The likelihood is asked only to top the new root up.
    auto model = Faulty(absl::StrCat("throw_in=likelihood,throws=1,instance=", engine.name));
    PlannerOptions options = Options(engine);
    options.particles = 1000;
    absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, options);
    ASSERT_TRUE(planner.ok()) << planner.status();
    ASSERT_TRUE((*planner)->Plan(Sims(500)).ok());
    const RootCheckpoint before = (*planner)->Checkpoint();
    const int64_t nodes = (*planner)->node_count();
    absl::Status advanced = (*planner)->Advance(0, 1);
    ASSERT_EQ(advanced.code(), absl::StatusCode::kInternal) << advanced;
    EXPECT_THAT(advanced.message(), HasSubstr("preparing the real step threw std::runtime_error"));
    ExpectSameBelief(before, (*planner)->Checkpoint());
    EXPECT_EQ((*planner)->Checkpoint().rng, before.rng);
    EXPECT_EQ((*planner)->node_count(), nodes);
    EXPECT_TRUE((*planner)->Advance(0, 1).ok());
  }
}

TEST(ModelFaults, ACreateOrRestoreWhoseModelThrowsIsInternal) {
  // The initial belief, the reward range and the belief bound's
  // transitions are each asked while the planner is made.
  for (const char* entry : {"initial", "reward_range", "transitions"}) {
    SCOPED_TRACE(entry);
    auto model = Faulty(absl::StrCat("throw_in=", entry));
    PlannerOptions options;
    options.leaf_value = LeafValue::kBeliefBound;
    absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, options);
    ASSERT_EQ(planner.status().code(), absl::StatusCode::kInternal) << planner.status();
    EXPECT_THAT(planner.status().message(), HasSubstr("threw std::runtime_error 'injected fault'"));
  }
  auto model = Faulty("throw_in=valid_state,throws=1");
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, PlannerOptions());
  ASSERT_TRUE(planner.ok()) << planner.status();
  const RootCheckpoint before = (*planner)->Checkpoint();
  absl::Status restored = (*planner)->Restore(before, 1);
  ASSERT_EQ(restored.code(), absl::StatusCode::kInternal) << restored;
  EXPECT_THAT(restored.message(), HasSubstr("the planner is as it was"));
  ExpectSameBelief(before, (*planner)->Checkpoint());
  EXPECT_TRUE((*planner)->Restore(before, 1).ok());
}

TEST(ModelFaults, AnExceptionThatIsNoStdExceptionIsNamedByItsType) {
  auto model = Faulty("throw_in=step,after=10,exception=other");
  absl::StatusOr<std::unique_ptr<Planner>> planner =
      Planner::Create(model, Options(kEngines[0]));
  ASSERT_TRUE(planner.ok()) << planner.status();
  absl::StatusOr<PlanResult> plan = (*planner)->Plan(Sims(1000));
  ASSERT_EQ(plan.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(plan.status().message(), HasSubstr("a search threw int;"));
}

TEST(ModelFaults, ASearchOnItsOwnDeepStackThreadCarriesTheThrowBack) {
  // No discount and a deep horizon: the search runs on a thread of its own
  // (planner/deep_stack.h), where an escaping exception would end the process.
  auto model = Faulty("throw_in=step,after=5000");
  PlannerOptions options = Options(kEngines[0]);
  options.gamma = 1.0;
  options.max_depth = 3000;
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, options);
  ASSERT_TRUE(planner.ok()) << planner.status();
  absl::StatusOr<PlanResult> plan = (*planner)->Plan(Sims(100000));
  EXPECT_EQ(plan.status().code(), absl::StatusCode::kInternal) << plan.status();
}

TEST(ModelFaults, TheExperimentRunnerReportsTheThrowInsteadOfAborting) {
  LoadFaultyPlugin();
  // In the planner's search, and in the runner's own world steps.
  for (const char* params : {"throw_in=step,after=20000", "throw_in=initial,after=3000"}) {
    SCOPED_TRACE(params);
    ExperimentConfig config;
    config.domain = "faulty_tiger";
    config.params = params;
    config.planner.leaf_value = LeafValue::kRollout;
    config.planner.particles = 500;
    config.planner.search_threads = 2;
    config.episodes = 8;
    config.max_steps = 20;
    config.sims_per_step = 500;
    config.threads = 2;
    absl::StatusOr<v1::ExperimentSummary> summary = RunExperiment(config);
    ASSERT_EQ(summary.status().code(), absl::StatusCode::kInternal) << summary.status();
    EXPECT_THAT(summary.status().message(),
                AllOf(HasSubstr("domain 'faulty_tiger': "), HasSubstr("'injected fault'")));
  }
}

TEST(ModelFaults, TheOperatorsLogShowsAModelFaultAtAnyVerbosity) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  const absl::Status fault = NameDomain(
      ModelFault(std::make_exception_ptr(std::runtime_error("boom")), "a search"), "mine");
  RpcLog(/*verbosity=*/0, "Plan", "abc", "", out).Done(fault);
  std::rewind(out);
  char line[512] = {};
  ASSERT_NE(std::fgets(line, sizeof line, out), nullptr);
  EXPECT_THAT(std::string(line),
              AllOf(HasSubstr("method=Plan"), HasSubstr("code=13"),
                    HasSubstr(R"(domain \'mine\': a search threw std::runtime_error \'boom\')")));
  std::fclose(out);
}

// The server: a session on the faulty model and a bystander on Tiger.
class ServerModelFaultsTest : public ServerFixture {
 protected:
  void SetUp() override {
    LoadFaultyPlugin();
    ServerFixture::SetUp();
  }

  v1::CreateSessionRequest Request(const std::string& params, int threads = 1,
                                   const std::string& parallel = "") {
    v1::CreateSessionRequest request;
    request.set_domain("faulty_tiger");
    request.set_params(params);
    request.mutable_planner()->set_seed(3);
    request.mutable_planner()->set_particles(500);
    request.mutable_planner()->set_leaf_value("rollout");
    request.mutable_planner()->set_search_threads(threads);
    request.mutable_planner()->set_parallel_search(parallel);
    return request;
  }

  grpc::Status Plan(const std::string& id, int64_t sims, v1::PlanResponse* out = nullptr) {
    v1::PlanRequest request;
    request.set_session_id(id);
    request.set_max_simulations(sims);
    request.mutable_time_budget()->set_seconds(10);
    v1::PlanResponse ignored;
    return stub_->Plan(Context().get(), request, out != nullptr ? out : &ignored);
  }

  grpc::Status Advance(const std::string& id, int action, int observation) {
    v1::AdvanceRequest request;
    request.set_session_id(id);
    request.set_action_index(action);
    request.set_observation_index(observation);
    v1::AdvanceResponse response;
    return stub_->Advance(Context().get(), request, &response);
  }

  v1::Belief Belief(const std::string& id) {
    v1::GetBeliefRequest request;
    request.set_session_id(id);
    v1::Belief belief;
    grpc::Status s = stub_->GetBelief(Context().get(), request, &belief);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return belief;
  }

  int64_t Steps(const std::string& id) {
    v1::ListSessionsResponse listed;
    EXPECT_TRUE(stub_->ListSessions(Context().get(), {}, &listed).ok());
    for (const v1::SessionSummary& s : listed.sessions()) {
      if (s.session_id() == id) return s.steps();
    }
    return -1;
  }

  static void ExpectFault(const grpc::Status& s, const std::string& during) {
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INTERNAL) << s.error_message();
    EXPECT_THAT(s.error_message(),
                AllOf(HasSubstr("domain 'faulty_tiger': "), HasSubstr(during),
                      HasSubstr("'injected fault'")));
  }

  // A Tiger session that plans over and over while `until` is false, and
  // counts the Plans that failed.
  struct Bystander {
    std::atomic<bool> until{false};
    std::atomic<int> plans{0}, failed{0};
    std::thread thread;
    ~Bystander() {  // a failed assertion returns early
      until = true;
      if (thread.joinable()) thread.join();
    }
  };
  void StartBystander(Bystander* b) {
    v1::CreateSessionRequest request;
    request.set_domain("tiger");
    const std::string id = CreateSession(request).session_id();
    b->thread = std::thread([this, b, id] {
      while (!b->until.load()) {
        (Plan(id, 300).ok() ? b->plans : b->failed)++;
      }
    });
  }
  static void StopBystander(Bystander* b) {
    b->until = true;
    b->thread.join();
    EXPECT_GT(b->plans.load(), 0);
    EXPECT_EQ(b->failed.load(), 0);
  }
};

TEST_F(ServerModelFaultsTest, APlanWhoseModelThrowsIsInternalOnEveryEngineAndNoOtherSessionNotices) {
  struct Mode {
    const char* name;
    int threads;
    const char* parallel;
    bool background;
  };
  for (const Mode& mode : {Mode{"one thread", 1, "", false}, Mode{"root trees", 2, "root_trees", false},
                           Mode{"shared tree", 2, "shared_tree", false},
                           Mode{"background searches", 2, "root_trees", true}}) {
    SCOPED_TRACE(mode.name);
    ServiceLimits limits;
    limits.background_searches = mode.background;
    Start(limits);
    Bystander bystander;
    StartBystander(&bystander);
    const v1::Session session = CreateSession(Request(
        absl::StrCat("throw_in=step,after=20000,throws=1,instance=", mode.name), mode.threads,
        mode.parallel));
    const std::string& id = session.session_id();
    ASSERT_TRUE(Advance(id, 0, 0).ok());
    const v1::Belief before = Belief(id);
    ExpectFault(Plan(id, 1000000),
                "a search threw std::runtime_error 'injected fault'; the search tree was dropped");
    // As it was: the step, the belief.
    EXPECT_EQ(Steps(id), 1);
    const v1::Belief after = Belief(id);
    EXPECT_EQ(after.particles(), before.particles());
    EXPECT_DOUBLE_EQ(after.entropy(), before.entropy());
    // The model works again: so does the session.
    v1::PlanResponse plan;
    grpc::Status planned = Plan(id, 2000, &plan);
    EXPECT_TRUE(planned.ok()) << planned.error_message();
    EXPECT_GE(plan.simulations(), 2000);
    EXPECT_TRUE(Advance(id, 0, 1).ok());
    StopBystander(&bystander);
  }
}

TEST_F(ServerModelFaultsTest, APlanStreamWhoseModelThrowsEndsInternal) {
  const std::string id = CreateSession(Request("throw_in=step,after=3000,throws=1")).session_id();
  v1::PlanStreamRequest request;
  request.mutable_plan()->set_session_id(id);
  request.mutable_plan()->mutable_time_budget()->set_seconds(5);
  request.mutable_report_interval()->set_nanos(20'000'000);
  auto context = Context();
  auto reader = stub_->PlanStream(context.get(), request);
  v1::PlanResponse message;
  while (reader->Read(&message)) {
  }
  ExpectFault(reader->Finish(), "a search threw");
  EXPECT_TRUE(Plan(id, 500).ok());
}

TEST_F(ServerModelFaultsTest, AnAdvanceWhoseModelThrowsLeavesTheStepUntaken) {
  // In the step's preparation (the likelihood tops the root up), and in
  // the names of the new belief's states the answer carries.
  // (CreateSession's description names the two states first.)
  for (const char* params : {"throw_in=likelihood,throws=1", "throw_in=state_name,after=2,throws=1"}) {
    SCOPED_TRACE(params);
    const std::string id = CreateSession(Request(params)).session_id();
    ASSERT_TRUE(Plan(id, 300).ok());
    ExpectFault(Advance(id, 0, 1), "threw std::runtime_error");
    EXPECT_EQ(Steps(id), 0);
    const v1::Belief belief = Belief(id);
    EXPECT_EQ(belief.particles(), 500);
    ASSERT_TRUE(Advance(id, 0, 1).ok());
    EXPECT_EQ(Steps(id), 1);
  }
}

TEST_F(ServerModelFaultsTest, ACreateSessionWhoseModelThrowsCreatesNothing) {
  // The description's names, and the initial belief.
  for (const char* params : {"throw_in=action_name,throws=1", "throw_in=initial,throws=1"}) {
    SCOPED_TRACE(params);
    v1::Session session;
    ExpectFault(stub_->CreateSession(Context().get(), Request(params), &session), "threw");
    EXPECT_EQ(server_.service->sessions().size(), 0u);
    const v1::Session created = CreateSession(Request(params));
    EXPECT_FALSE(created.session_id().empty());
    v1::DeleteSessionRequest deletion;
    deletion.set_session_id(created.session_id());
    v1::DeleteSessionResponse deleted;
    EXPECT_TRUE(stub_->DeleteSession(Context().get(), deletion, &deleted).ok());
  }
}

TEST_F(ServerModelFaultsTest, ARestoreWhoseModelThrowsIsInternalAndTheStoredSessionStays) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / absl::StrCat("pomcpe-model-faults-", getpid());
  std::filesystem::create_directories(dir);
  absl::StatusOr<std::unique_ptr<SessionStore>> opened =
      OpenSessionStore(absl::StrCat("sqlite:", (dir / "sessions.db").string()), {});
  ASSERT_TRUE(opened.ok()) << opened.status();
  ServiceLimits limits;
  limits.store = std::shared_ptr<SessionStore>(*std::move(opened));
  Start(limits);
  // A restore asks every stored particle whether it is a state; a new
  // server's model is a new instance, whose first answer throws.
  const std::string id = CreateSession(Request("throw_in=valid_state,throws=1,instance=restore")).session_id();
  ASSERT_TRUE(Advance(id, 0, 1).ok());
  Start(limits);
  v1::GetBeliefRequest request;
  request.set_session_id(id);
  v1::Belief belief;
  ExpectFault(stub_->GetBelief(Context().get(), request, &belief), "restoring the planner");
  EXPECT_EQ(Steps(id), 1);  // restored now: the model answers
  std::filesystem::remove_all(dir);  // the store's file stays open until TearDown
}

}  // namespace
}  // namespace pomcpe
