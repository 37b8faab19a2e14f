// Copyright 2026 The pomcpe Authors.
//
// The real gRPC server on 127.0.0.1 with an ephemeral port, called through the
// generated stubs: every RPC, every error code, and that a failed call leaves
// the session exactly as it was.

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "domains/long_hallway.h"
#include "domains/registry.h"
#include "experiment/runner.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "google/protobuf/util/time_util.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "planner/planner.h"
#include "server/access.h"
#include "server/planner_config.h"
#include "server/server.h"
#include "tests/service_fixture.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;
using ::google::protobuf::util::MessageDifferencer;
using ::google::protobuf::util::TimeUtil;
using ::testing::HasSubstr;

// POMCPe sessions recommend the most visited action (planner/options.h):
// the answer must be that one, named as the model names it.
void ExpectBestIsMostVisited(const v1::PlanResponse& plan) {
  ASSERT_GT(plan.actions_size(), 0);
  int64_t most = 0;
  for (const v1::ActionStatistics& a : plan.actions()) most = std::max<int64_t>(most, a.visits());
  bool found = false;
  for (const v1::ActionStatistics& a : plan.actions()) {
    if (a.action() != plan.best_action()) continue;
    found = true;
    EXPECT_EQ(a.visits(), most) << "best action " << a.name();
    EXPECT_EQ(a.name(), plan.best_action_name());
  }
  EXPECT_TRUE(found) << "best action " << plan.best_action() << " is none of the root's";
  EXPECT_GT(most, 0);
}

class ServiceTest : public ServerFixture {
 protected:

  std::string Create(const std::string& params = "", uint64_t seed = 7,
                     v1::Algorithm algorithm = v1::POMCPE) {
    v1::CreateSessionRequest request;
    request.set_domain("long_hallway");
    request.set_params(params);
    request.mutable_planner()->set_seed(seed);
    request.mutable_planner()->set_algorithm(algorithm);
    return CreateSession(request).session_id();
  }

  grpc::Status Plan(const std::string& id, int64_t sims, v1::PlanResponse* out,
                    absl::Duration time = absl::ZeroDuration()) {
    v1::PlanRequest request;
    request.set_session_id(id);
    request.set_max_simulations(sims);
    *request.mutable_time_budget() =
        TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(time));
    return stub_->Plan(Context().get(), request, out);
  }

  grpc::Status Advance(const std::string& id, int action, int observation,
                       v1::AdvanceResponse* out = nullptr) {
    v1::AdvanceRequest request;
    request.set_session_id(id);
    request.set_action_index(action);
    request.set_observation_index(observation);
    v1::AdvanceResponse ignored;
    return stub_->Advance(Context().get(), request, out ? out : &ignored);
  }

  v1::Belief Belief(const std::string& id) {
    v1::GetBeliefRequest request;
    request.set_session_id(id);
    v1::Belief b;
    EXPECT_TRUE(stub_->GetBelief(Context().get(), request, &b).ok());
    return b;
  }

  // The session behaves exactly as a fresh twin created with the same seed.
  void ExpectLikeTwin(const std::string& id, uint64_t seed) {
    const std::string twin = Create("", seed);
    EXPECT_TRUE(MessageDifferencer::Equals(Belief(id), Belief(twin)));
    v1::PlanResponse a, b;
    ASSERT_TRUE(Plan(id, 500, &a).ok());
    ASSERT_TRUE(Plan(twin, 500, &b).ok());
    a.clear_elapsed();
    a.clear_search_time();
    b.clear_elapsed();
    b.clear_search_time();
    EXPECT_TRUE(MessageDifferencer::Equals(a, b)) << a.DebugString() << b.DebugString();
  }
};

TEST_F(ServiceTest, ListsAndDescribesTheBuiltinDomains) {
  v1::ListDomainsResponse domains;
  ASSERT_TRUE(stub_->ListDomains(Context().get(), {}, &domains).ok());
  ASSERT_EQ(domains.domains_size(), 4);
  EXPECT_EQ(domains.domains(0).name(), "long_hallway");
  EXPECT_EQ(domains.domains(3).name(), "pomdp_file");
  EXPECT_EQ(domains.domains(3).parameters(0).name(), "path");
  v1::DescribeDomainRequest request;
  request.set_domain("long_hallway");
  request.set_params("k1=2,k2=2");
  v1::DomainDescription d;
  ASSERT_TRUE(stub_->DescribeDomain(Context().get(), request, &d).ok());
  EXPECT_EQ(d.num_states(), 104);
  EXPECT_EQ(d.action_names_size(), 5);
  EXPECT_EQ(d.observation_names_size(), 48);
  EXPECT_EQ(d.action_names(1), "forward");
  EXPECT_TRUE(d.episodic());
  ASSERT_EQ(d.state_names_size(), 104);
  EXPECT_EQ(d.state_names(0), "L/A/north");
}

TEST_F(ServiceTest, PlanAdvanceBeliefListDeleteRoundTrip) {
  const std::string id = Create("start=E");
  EXPECT_EQ(id.size(), 32u);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(id, 3000, &plan).ok());
  EXPECT_EQ(plan.simulations(), 3000);
  EXPECT_EQ(plan.actions_size(), 5);
  EXPECT_EQ(plan.best_action_name(), "backward");  // into F: the information
  // Enter F of the left hallway, by names this time.
  auto model = *MakeModel("long_hallway", "start=E");
  Rng rng(1);
  const StepResult step = model->Step(
      static_cast<const LongHallway&>(*model).MakeState(LongHallway::kLeftHallway, 1, 2,
                                                        LongHallway::kWest),
      LongHallway::kBackward, rng);
  v1::AdvanceRequest request;
  request.set_session_id(id);
  request.set_action_name("backward");
  request.set_observation_name(model->ObservationName(step.observation));
  v1::AdvanceResponse advanced;
  ASSERT_TRUE(stub_->Advance(Context().get(), request, &advanced).ok());
  EXPECT_EQ(advanced.steps(), 1);
  EXPECT_EQ(advanced.belief().entropy(), 0.0);
  ASSERT_EQ(advanced.belief().top_size(), 1);
  EXPECT_EQ(advanced.belief().top(0).name(), "L/F/west");
  v1::ListSessionsResponse list;
  ASSERT_TRUE(stub_->ListSessions(Context().get(), {}, &list).ok());
  ASSERT_EQ(list.sessions_size(), 1);
  EXPECT_EQ(list.sessions(0).steps(), 1);
  v1::DeleteSessionRequest del;
  del.set_session_id(id);
  v1::DeleteSessionResponse deleted;
  ASSERT_TRUE(stub_->DeleteSession(Context().get(), del, &deleted).ok());
  EXPECT_EQ(stub_->DeleteSession(Context().get(), del, &deleted).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(ServiceTest, BadRequestsGetTheirCodesAndChangeNothing) {
  const std::string id = Create("", 11);
  v1::PlanResponse plan;
  EXPECT_EQ(Plan("no-such-session", 10, &plan).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Plan(id, 0, &plan).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Plan(id, -5, &plan).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  grpc::Status too_long = Plan(id, 0, &plan, absl::Hours(5));
  EXPECT_EQ(too_long.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(too_long.error_message(), HasSubstr("--max_budget"));
  v1::PlanRequest negative;
  negative.set_session_id(id);
  negative.mutable_time_budget()->set_nanos(-1000);
  EXPECT_EQ(stub_->Plan(Context().get(), negative, &plan).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  EXPECT_EQ(Advance(id, 9, 0).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Advance(id, 0, 48).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::AdvanceRequest by_name;
  by_name.set_session_id(id);
  by_name.set_action_name("jump");
  by_name.set_observation_index(0);
  v1::AdvanceResponse ignored;
  grpc::Status unknown = stub_->Advance(Context().get(), by_name, &ignored);
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(unknown.error_message(), HasSubstr("wait, forward, backward"));
  by_name.clear_action();
  EXPECT_EQ(stub_->Advance(Context().get(), by_name, &ignored).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // Forward from A cannot show room F's "left" observation.
  grpc::Status impossible = Advance(id, LongHallway::kForward, 16);
  EXPECT_EQ(impossible.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(impossible.error_message(), HasSubstr("not possible"));

  v1::GetBeliefRequest belief;
  belief.set_session_id(id);
  belief.set_top_k(-1);
  v1::Belief b;
  EXPECT_EQ(stub_->GetBelief(Context().get(), belief, &b).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  // None of it touched the session.
  ExpectLikeTwin(id, 11);
}

TEST_F(ServiceTest, BadSessionRequestsAreRefusedWithTheFieldNamed) {
  v1::CreateSessionRequest request;
  v1::Session session;
  request.set_domain("chess");
  EXPECT_EQ(stub_->CreateSession(Context().get(), request, &session).error_code(),
            grpc::StatusCode::NOT_FOUND);
  request.set_domain("long_hallway");
  request.set_params("k9=1");
  grpc::Status bad_param = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(bad_param.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad_param.error_message(), HasSubstr("k1, k2, start"));
  request.clear_params();
  request.mutable_planner()->set_c(std::nan(""));
  grpc::Status nan_c = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(nan_c.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(nan_c.error_message(), HasSubstr("planner.c"));
  request.mutable_planner()->clear_c();
  request.mutable_planner()->set_particles(-3);
  EXPECT_EQ(stub_->CreateSession(Context().get(), request, &session).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  request.mutable_planner()->set_particles(0);
  request.mutable_planner()->set_variant("best");
  EXPECT_EQ(stub_->CreateSession(Context().get(), request, &session).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  v1::ListSessionsResponse list;
  ASSERT_TRUE(stub_->ListSessions(Context().get(), {}, &list).ok());
  EXPECT_EQ(list.sessions_size(), 0);
}

TEST_F(ServiceTest, EndedEpisodeRefusesPlanAndAdvance) {
  const std::string id = Create("start=E");
  auto model = *MakeModel("long_hallway", "start=E");
  const auto& lh = static_cast<const LongHallway&>(*model);
  State s = lh.MakeState(LongHallway::kLeftHallway, 1, 2, LongHallway::kWest);
  Rng rng(1);
  for (int a : {2, 1, 1, 4, 1, 1, 3, 1, 1}) {  // the optimal run in L
    const StepResult r = lh.Step(s, a, rng);
    ASSERT_TRUE(Advance(id, a, r.observation).ok());
    s = r.next;
  }
  v1::PlanResponse plan;
  // Refused because the episode is over, and saying so: not some other
  // precondition (an impossible observation is FAILED_PRECONDITION too).
  const grpc::Status planned = Plan(id, 10, &plan);
  EXPECT_EQ(planned.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(planned.error_message(), HasSubstr("the episode has ended"));
  const grpc::Status advanced = Advance(id, 0, 0);
  EXPECT_EQ(advanced.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(advanced.error_message(), HasSubstr("the episode has ended"));
  // The refusals changed nothing: the session is still at its last step.
  v1::ListSessionsResponse listed;
  ASSERT_TRUE(stub_->ListSessions(Context().get(), v1::ListSessionsRequest(), &listed).ok());
  ASSERT_EQ(listed.sessions_size(), 1);
  EXPECT_EQ(listed.sessions(0).steps(), 9);
  EXPECT_TRUE(listed.sessions(0).terminal());
}

TEST_F(ServiceTest, SessionLimitIsResourceExhaustedAndSparesTheOthers) {
  TearDown();
  ServiceLimits limits;
  limits.sessions.max_sessions = 2;
  Start(limits);
  const std::string a = Create(), b = Create();
  v1::CreateSessionRequest request;
  request.set_domain("tiger");
  v1::Session session;
  grpc::Status full = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(full.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(full.error_message(), HasSubstr("--max_sessions"));
  v1::PlanResponse plan;
  EXPECT_TRUE(Plan(a, 100, &plan).ok());
  EXPECT_TRUE(Plan(b, 100, &plan).ok());
}

TEST_F(ServiceTest, APlanThatRanAllItsSimulationsDidNotStopEarlyWhateverItsTime) {
  // What `pomcpe plan S --sims=5000` sends: a simulation count that ends
  // long before its (default) time. On both RPCs, with admission control's
  // turns (one slot, handed over every millisecond) and without.
  for (int slots : {0, 1}) {
    SCOPED_TRACE(slots);
    ServiceLimits limits;
    limits.search_slots = slots == 0 ? -1 : slots;
    limits.search_slice = absl::Milliseconds(1);
    Start(limits);
    const std::string id = Create("k1=2,k2=2");
    v1::PlanResponse plan;
    ASSERT_TRUE(Plan(id, 5000, &plan, absl::Seconds(2)).ok());
    EXPECT_EQ(plan.simulations(), 5000);
    EXPECT_FALSE(plan.stopped_early());
    v1::PlanStreamRequest request;
    request.mutable_plan()->set_session_id(id);
    request.mutable_plan()->set_max_simulations(5000);
    request.mutable_plan()->mutable_time_budget()->set_seconds(2);
    auto context = Context();
    auto reader = stub_->PlanStream(context.get(), request);
    v1::PlanResponse last;
    while (reader->Read(&last)) {
    }
    ASSERT_TRUE(reader->Finish().ok());
    EXPECT_EQ(last.simulations(), 5000);
    EXPECT_TRUE(last.final());
    EXPECT_FALSE(last.stopped_early());
  }
}

TEST_F(ServiceTest, TimeBudgetAndShorterDeadlineAreHonoured) {
  // A margin far above the default: a loaded CI machine can hold a thread
  // off the core for tens of milliseconds, and the test is about the rule,
  // not about the scheduler.
  ServiceLimits limits;
  limits.deadline_margin = absl::Milliseconds(150);
  Start(limits);
  const std::string id = Create("k1=2,k2=2");
  v1::PlanResponse plan;
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(Plan(id, 0, &plan, absl::Milliseconds(50)).ok());
  // Loose on purpose: the benchmark issue measures overshoot precisely.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(1000));
  EXPECT_GT(plan.simulations(), 1);
  EXPECT_FALSE(plan.stopped_early());  // the budget came first, not the deadline
  // A 5 s budget under a 1.5 s deadline: the search stops the margin before
  // the deadline and the answer, the best action found so far, arrives in time.
  v1::PlanRequest request;
  request.set_session_id(id);
  request.mutable_time_budget()->set_seconds(5);
  auto context = Context(std::chrono::milliseconds(1500));
  grpc::Status s = stub_->Plan(context.get(), request, &plan);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_TRUE(plan.stopped_early());
  ExpectBestIsMostVisited(plan);
  const int64_t elapsed_ms = TimeUtil::DurationToMilliseconds(plan.elapsed());
  EXPECT_LT(elapsed_ms, 1500);
  EXPECT_GT(elapsed_ms, 500);  // it searched until near the deadline, not just once
}

TEST_F(ServiceTest, SearchThreadsAndTheirKindAreSessionParametersBoundedByTheServer) {
  ServiceLimits limits;
  limits.max_search_threads = 2;
  Start(limits);
  v1::CreateSessionRequest request;
  request.set_domain("long_hallway");
  request.mutable_planner()->set_search_threads(2);
  v1::Session session = CreateSession(request);
  ASSERT_FALSE(session.session_id().empty());
  EXPECT_EQ(session.planner().search_threads(), 2);
  EXPECT_EQ(session.planner().parallel_search(), "root_trees");  // the default, echoed
  EXPECT_EQ(session.planner().virtual_loss(), 1.0);
  v1::PlanResponse plan;
  ASSERT_TRUE(Plan(session.session_id(), 4000, &plan).ok());
  EXPECT_EQ(plan.simulations(), 4000);
  ExpectBestIsMostVisited(plan);

  request.mutable_planner()->set_parallel_search("shared_tree");
  request.mutable_planner()->set_virtual_loss(0.5);
  session = CreateSession(request);
  ASSERT_FALSE(session.session_id().empty());
  EXPECT_EQ(session.planner().parallel_search(), "shared_tree");
  EXPECT_EQ(session.planner().virtual_loss(), 0.5);
  ASSERT_TRUE(Plan(session.session_id(), 4000, &plan).ok());
  EXPECT_EQ(plan.simulations(), 4000);
  ExpectBestIsMostVisited(plan);

  // Refused, each naming its field: more threads than the server allows, an
  // unknown kind, a negative virtual loss.
  request.mutable_planner()->set_search_threads(3);
  grpc::Status s = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("search_threads"));
  request.mutable_planner()->set_search_threads(2);
  request.mutable_planner()->set_parallel_search("lock_free");
  s = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("parallel_search"));
  request.mutable_planner()->set_parallel_search("shared_tree");
  request.mutable_planner()->set_virtual_loss(-1);
  s = stub_->CreateSession(Context().get(), request, &session);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("virtual_loss"));
}

TEST(PlannerConfig, ParallelSearchSurvivesTheRoundTripTheCliMakes) {
  // The CLI builds its request with ConfigFromOptions; the server reads it
  // back with OptionsFromConfig.
  PlannerOptions o;
  o.search_threads = 2;
  o.parallel_search = ParallelSearch::kSharedTree;
  o.virtual_loss = 0.25;
  absl::StatusOr<PlannerOptions> back = OptionsFromConfig(ConfigFromOptions(o, "default"), 1000);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->search_threads, 2);
  EXPECT_EQ(back->parallel_search, ParallelSearch::kSharedTree);
  EXPECT_EQ(back->virtual_loss, 0.25);
}

TEST(PlannerConfig, EntropyCapSurvivesTheRoundTripEitherWay) {
  for (bool cap : {false, true}) {
    PlannerOptions o;
    o.entropy_cap = cap;
    absl::StatusOr<PlannerOptions> back =
        OptionsFromConfig(ConfigFromOptions(o, "default"), 1000);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(back->entropy_cap, cap);
  }
}


TEST_F(ServiceTest, OneSearchSlotStillAnswersEveryConcurrentPlanWithinItsBudget) {
  // Eight Plans of 100 ms, one slot: a queue that made Plans wait for the
  // slot beyond their budgets (a plain semaphore) would take 800 ms for the
  // last one. Time spent waiting counts against the budget, and the slot
  // changes hands every millisecond, so every Plan answers by its budget
  // with a search of its own.
  ServiceLimits limits;
  limits.search_slots = 1;
  Start(limits);
  std::vector<std::string> ids;
  for (int i = 0; i < 8; ++i) ids.push_back(Create("", 10 + i));
  std::vector<v1::PlanResponse> plans(ids.size());
  std::vector<grpc::Status> status(ids.size());
  std::vector<double> wall_ms(ids.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < ids.size(); ++i) {
    threads.emplace_back([&, i] {
      const auto start = std::chrono::steady_clock::now();
      status[i] = Plan(ids[i], 0, &plans[i], absl::Milliseconds(100));
      wall_ms[i] = std::chrono::duration<double, std::milli>(
                       std::chrono::steady_clock::now() - start).count();
    });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < ids.size(); ++i) {
    ASSERT_TRUE(status[i].ok()) << status[i].error_message();
    ExpectBestIsMostVisited(plans[i]);
    EXPECT_GT(plans[i].simulations(), 1) << "plan " << i << " never got the core";
    // Generous for sanitizer builds and a loaded machine; 800 ms is the bug.
    EXPECT_LT(wall_ms[i], 400) << "plan " << i;
  }
}

TEST_F(ServiceTest, ASearchTakenInTurnsIsTheSearchItWouldHaveBeenAlone) {
  // One slot, two concurrent Plans of 30 000 simulations: each runs in
  // turns of a slice, on a background worker thread, while the other waits.
  // Budgets by simulation count, not time: a background thread may be
  // starved while other tests run, and this test is about the turns. A
  // turn must carry on the search where the last one stopped: the same
  // simulations in the same order as one uninterrupted search, so the same
  // tree as a third session with the same seed planning alone.
  constexpr int64_t kSimulations = 30'000;
  ServiceLimits limits;
  limits.search_slots = 1;
  limits.background_searches = true;  // turns on search workers; the other tests run without
  Start(limits);
  const std::string alone = Create("", 21);
  v1::PlanResponse expected;
  ASSERT_TRUE(Plan(alone, kSimulations, &expected).ok());
  const std::vector<std::string> ids = {Create("", 21), Create("", 21)};
  std::vector<v1::PlanResponse> plans(ids.size());
  std::vector<grpc::Status> status(ids.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < ids.size(); ++i) {
    threads.emplace_back([&, i] { status[i] = Plan(ids[i], kSimulations, &plans[i]); });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < ids.size(); ++i) {
    ASSERT_TRUE(status[i].ok()) << status[i].error_message();
    EXPECT_EQ(plans[i].simulations(), kSimulations) << "plan " << i;
    EXPECT_EQ(plans[i].nodes(), expected.nodes()) << "plan " << i;
    EXPECT_EQ(plans[i].max_depth(), expected.max_depth()) << "plan " << i;
    EXPECT_FALSE(plans[i].stopped_early()) << "plan " << i;
    ASSERT_EQ(plans[i].actions_size(), expected.actions_size());
    for (int a = 0; a < expected.actions_size(); ++a) {
      EXPECT_EQ(plans[i].actions(a).visits(), expected.actions(a).visits()) << "action " << a;
      EXPECT_EQ(plans[i].actions(a).q(), expected.actions(a).q()) << "action " << a;
    }
  }
}

TEST_F(ServiceTest, PlanStreamReportsTheAnytimeActionAndEndsWithTheFinal) {
  const std::string id = Create();
  v1::PlanStreamRequest request;
  request.mutable_plan()->set_session_id(id);
  request.mutable_plan()->mutable_time_budget()->set_nanos(200'000'000);
  request.mutable_report_interval()->set_nanos(40'000'000);
  auto context = Context();
  auto reader = stub_->PlanStream(context.get(), request);
  std::vector<v1::PlanResponse> messages;
  v1::PlanResponse r;
  while (reader->Read(&r)) messages.push_back(r);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_GE(messages.size(), 3u);
  for (size_t i = 0; i + 1 < messages.size(); ++i) {
    EXPECT_FALSE(messages[i].final());
    EXPECT_LT(messages[i].simulations(), messages[i + 1].simulations());
  }
  EXPECT_TRUE(messages.back().final());
  v1::PlanStreamRequest bad = request;
  bad.mutable_report_interval()->set_nanos(10);
  auto context2 = Context();
  auto rejected = stub_->PlanStream(context2.get(), bad);
  while (rejected->Read(&r)) {
  }
  EXPECT_EQ(rejected->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(ServiceTest, ConcurrentSessionsMatchTheirSerialRuns) {
  constexpr int kSessions = 16, kRounds = 50;
  auto model = std::shared_ptr<const Model>(*MakeModel("long_hallway", ""));
  // Serial reference: the same planners in-process, the same worlds.
  std::vector<std::vector<int>> expected(kSessions);
  for (int i = 0; i < kSessions; ++i) {
    PlannerOptions o;
    o.seed = 100 + i;
    auto planner = *Planner::Create(model, o);
    Rng world(i);
    State s = model->SampleInitialState(world);
    Budget budget;
    budget.simulations = 100;
    for (int t = 0; t < kRounds && !planner->terminal(); ++t) {
      const int a = planner->Plan(budget)->best_action;
      expected[i].push_back(a);
      const StepResult r = model->Step(s, a, world);
      if (r.terminal || !planner->Advance(a, r.observation).ok()) break;
      s = r.next;
    }
  }
  std::vector<std::vector<int>> got(kSessions);
  std::vector<std::thread> threads;
  for (int i = 0; i < kSessions; ++i) {
    threads.emplace_back([&, i] {
      const std::string id = Create("", 100 + i);
      Rng world(i);
      State s = model->SampleInitialState(world);
      for (int t = 0; t < kRounds; ++t) {
        v1::PlanResponse plan;
        if (!Plan(id, 100, &plan).ok()) break;
        got[i].push_back(plan.best_action());
        const StepResult r = model->Step(s, plan.best_action(), world);
        if (r.terminal || !Advance(id, plan.best_action(), r.observation).ok()) break;
        s = r.next;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kSessions; ++i) EXPECT_EQ(got[i], expected[i]) << "session " << i;
}

TEST_F(ServiceTest, HealthServiceReportsServing) {
  auto health = grpc::health::v1::Health::NewStub(channel_);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(health->Check(Context().get(), request, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  request.set_service("pomcpe.v1.Planner");
  ASSERT_TRUE(health->Check(Context().get(), request, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
}

// A session of Tiger, as CreateSession makes one, for the manager's tests.
std::shared_ptr<Session> TigerSession(const std::shared_ptr<const Model>& model) {
  auto session = std::make_shared<Session>(NewSecret(), "", "tiger", "", model);
  MutexLock lock(&session->mu);
  session->planner = *Planner::Create(model, PlannerOptions{});
  session->last_used = absl::Now();
  return session;
}

TEST(SessionManager, IdleSessionsExpireAndBusyOnesDoNot) {
  SessionLimits limits;
  limits.idle_timeout = absl::Seconds(10);
  SessionManager manager(limits);
  auto model = std::shared_ptr<const Model>(*MakeModel("tiger", ""));
  auto a = *manager.Add(TigerSession(model));
  auto b = *manager.Add(TigerSession(model));
  EXPECT_EQ(manager.ExpireIdle(absl::Now() + absl::Seconds(5)), 0);
  MutexLock busy(&b->mu);  // b is in a call
  EXPECT_EQ(manager.ExpireIdle(absl::Now() + absl::Seconds(11)), 1);
  EXPECT_FALSE(manager.Find(a->id).ok());
  EXPECT_TRUE(manager.Find(b->id).ok());
  EXPECT_NE(NewSecret(), NewSecret());
  EXPECT_EQ(NewSecret().size(), 32u);
}

// Trimming the heap took up to 61 ms per deletion when DeleteSession did it
// itself; the manager's thread does it instead, once for a burst.
TEST(SessionManager, DeletionsTrimTheHeapLaterAndOnceForABurst) {
  SessionLimits limits;
  limits.trim_interval = absl::Milliseconds(200);
  SessionManager manager(limits);
  auto model = std::shared_ptr<const Model>(*MakeModel("tiger", ""));
  constexpr int kSessions = 20;
  std::vector<std::string> ids;
  for (int i = 0; i < kSessions; ++i) {
    ids.push_back((*manager.Add(TigerSession(model)))->id);
  }
  EXPECT_EQ(manager.memory_trims(), 0);  // nothing was deleted yet
  const absl::Time start = absl::Now();
  for (const std::string& id : ids) ASSERT_TRUE(manager.Remove(id).ok());
  const absl::Duration removing = absl::Now() - start;
  const absl::Time give_up = absl::Now() + absl::Seconds(10);
  while (manager.memory_trims() == 0 && absl::Now() < give_up) absl::SleepFor(absl::Milliseconds(5));
  ASSERT_GE(manager.memory_trims(), 1) << "no trim within 10 s of the deletions";
  absl::SleepFor(2 * limits.trim_interval);  // time for any trim still pending
  // One trim per interval the deletions spanned, plus the last one.
  const int64_t bound = 2 + static_cast<int64_t>(removing / limits.trim_interval);
  EXPECT_LE(manager.memory_trims(), bound) << kSessions << " deletions in " << removing;
}

TEST_F(ServiceTest, GetTreeShowsTheTopOfTheTreeAsPlanLeftItBoundedAndByName) {
  const std::string id = Create("", 3);
  v1::PlanResponse planned;
  ASSERT_TRUE(Plan(id, 3000, &planned).ok());
  v1::GetTreeRequest request;
  request.set_session_id(id);
  v1::Tree tree;
  ASSERT_TRUE(stub_->GetTree(Context().get(), request, &tree).ok());
  ASSERT_GT(tree.nodes_size(), 1);
  EXPECT_LE(tree.nodes_size(), 200);
  EXPECT_EQ(tree.tree_nodes(), planned.nodes());
  const v1::TreeNode& root = tree.nodes(0);
  EXPECT_EQ(root.kind(), v1::TreeNode::BELIEF);
  EXPECT_EQ(root.parent(), -1);
  EXPECT_GE(root.visits(), 3000);
  EXPECT_GT(root.particles(), 0);
  // The root's actions are Plan's statistics, name for name.
  int root_actions = 0;
  for (const v1::TreeNode& n : tree.nodes()) {
    ASSERT_LT(n.parent(), n.id());  // breadth first: parents come first
    if (n.parent() != 0) continue;
    ASSERT_EQ(n.kind(), v1::TreeNode::ACTION);
    const v1::ActionStatistics& a = planned.actions(n.index());
    EXPECT_EQ(n.name(), a.name());
    EXPECT_EQ(n.visits(), a.visits());
    EXPECT_DOUBLE_EQ(n.q(), a.q());
    EXPECT_DOUBLE_EQ(n.dh(), a.dh());
    EXPECT_DOUBLE_EQ(n.max_dh(), a.max_dh());
    EXPECT_GE(n.entropy_term(), 0);
    ++root_actions;
  }
  EXPECT_GT(root_actions, 0);
  // Below them, beliefs named by observation, at depth 1, whose visits add
  // up to no more than their action's.
  bool saw_child = false;
  for (const v1::TreeNode& n : tree.nodes()) {
    if (n.kind() != v1::TreeNode::BELIEF || n.parent() < 0) continue;
    const v1::TreeNode& action = tree.nodes(n.parent());
    EXPECT_EQ(action.kind(), v1::TreeNode::ACTION);
    EXPECT_EQ(n.depth(), action.depth() + 1);
    EXPECT_LE(n.visits(), action.visits());
    EXPECT_FALSE(n.name().empty());
    saw_child = true;
  }
  EXPECT_TRUE(saw_child);

  // Bounded, and says so.
  request.set_max_nodes(3);
  ASSERT_TRUE(stub_->GetTree(Context().get(), request, &tree).ok());
  EXPECT_EQ(tree.nodes_size(), 3);
  EXPECT_TRUE(tree.truncated());
  request.clear_max_nodes();
  request.set_min_visits(1000000);
  ASSERT_TRUE(stub_->GetTree(Context().get(), request, &tree).ok());
  EXPECT_EQ(tree.nodes_size(), 1);
  request.set_min_visits(0);
  request.set_max_depth(1);
  ASSERT_TRUE(stub_->GetTree(Context().get(), request, &tree).ok());
  for (const v1::TreeNode& n : tree.nodes()) EXPECT_LE(n.depth(), 0);
  request.clear_max_depth();
  request.set_max_nodes(10001);
  EXPECT_EQ(stub_->GetTree(Context().get(), request, &tree).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  request.clear_max_nodes();
  EXPECT_EQ(stub_->GetTree(Anonymous().get(), request, &tree).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

}  // namespace
}  // namespace pomcpe
