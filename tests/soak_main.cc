// Copyright 2026 The pomcpe Authors.
//
// pomcpe-soak: many client threads each make a fixed number of mixed calls
// against one server (scripts/soak starts it on loopback): create, plan with
// small budgets, advance with valid and invalid input and with a wrong token,
// stream plans cancelled halfway, read beliefs, delete. Every call has a set
// of acceptable status codes; anything else is counted and shown. Bounded in
// count (--threads x --calls) and in time (a deadline on every call).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "bench/sample_stats.h"
#include "pomcpe/random.h"
#include "google/protobuf/util/time_util.h"
#include "grpcpp/grpcpp.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "host:port of the server (loopback)");
ABSL_FLAG(int, threads, 64, "client threads");
ABSL_FLAG(int, calls, 1000, "calls per thread");
ABSL_FLAG(uint64_t, seed, 1, "seed of the call mix");

namespace {

namespace v1 = ::pomcpe::v1;
using grpc::StatusCode;
using Clock = std::chrono::steady_clock;

struct Handle {
  std::string id, token;
};

struct Totals {
  std::mutex mu;
  int64_t calls = 0;
  int64_t unexpected = 0;
  std::vector<std::string> examples;
  std::vector<double> latency_ms;
  std::map<std::string, int64_t> by_code;
};

class Worker {
 public:
  Worker(std::shared_ptr<grpc::Channel> channel, uint64_t seed, Totals* totals)
      : stub_(v1::Planner::NewStub(channel)), rng_(seed), totals_(totals) {}

  void Run(int calls) {
    for (int i = 0; i < calls; ++i) Once();
    for (const Handle& h : sessions_) Delete(h);
    std::lock_guard<std::mutex> lock(totals_->mu);
    totals_->calls += calls_;
    totals_->unexpected += unexpected_;
    totals_->latency_ms.insert(totals_->latency_ms.end(), latency_.begin(), latency_.end());
    for (const auto& [k, v] : codes_) totals_->by_code[k] += v;
    for (const std::string& e : examples_) {
      if (totals_->examples.size() < 10) totals_->examples.push_back(e);
    }
  }

 private:
  std::unique_ptr<grpc::ClientContext> Context(const std::string& token,
                                               std::chrono::milliseconds timeout =
                                                   std::chrono::seconds(30)) {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + timeout);
    // Not a server error to count: Debian's gRPC 1.51 can fail a connect(2)
    // that is under way (grpc/grpc#35064); waiting reconnects (bench/load_main.cc).
    c->set_wait_for_ready(true);
    if (!token.empty()) c->AddMetadata("pomcpe-session-token", token);
    return c;
  }
  void Record(const char* op, const grpc::Status& s, std::set<StatusCode> ok, Clock::time_point t0) {
    ++calls_;
    latency_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    ++codes_[absl::StrCat(op, " ", s.error_code())];
    if (!ok.count(s.error_code())) {
      ++unexpected_;
      if (examples_.size() < 3) {
        examples_.push_back(absl::StrCat(op, ": code ", s.error_code(), " ", s.error_message()));
      }
    }
  }

  void Create() {
    v1::CreateSessionRequest request;
    request.set_domain(rng_.Bernoulli(0.5) ? "tiger" : "long_hallway");
    request.mutable_planner()->set_seed(rng_.Next() % 1000);
    request.mutable_planner()->set_particles(200);
    v1::Session session;
    const auto t0 = Clock::now();
    grpc::Status s = stub_->CreateSession(Context("").get(), request, &session);
    Record("create", s, {StatusCode::OK, StatusCode::RESOURCE_EXHAUSTED}, t0);
    if (s.ok()) sessions_.push_back({session.session_id(), session.session_token()});
  }

  void Delete(const Handle& h) {
    v1::DeleteSessionRequest request;
    request.set_session_id(h.id);
    v1::DeleteSessionResponse r;
    const auto t0 = Clock::now();
    Record("delete", stub_->DeleteSession(Context(h.token).get(), request, &r),
           {StatusCode::OK}, t0);
  }

  void Once() {
    if (sessions_.empty() || (sessions_.size() < 4 && rng_.Bernoulli(0.1))) {
      Create();
      return;
    }
    const size_t pick = rng_.Uniform(static_cast<uint32_t>(sessions_.size()));
    const Handle h = sessions_[pick];
    const uint32_t op = rng_.Uniform(100);
    const auto t0 = Clock::now();
    if (op < 35) {  // plan, small budget
      v1::PlanRequest request;
      request.set_session_id(h.id);
      request.set_max_simulations(20 + rng_.Uniform(200));
      v1::PlanResponse r;
      grpc::Status s = stub_->Plan(Context(h.token).get(), request, &r);
      Record("plan", s, {StatusCode::OK, StatusCode::FAILED_PRECONDITION}, t0);
    } else if (op < 60) {  // advance with a valid action and any observation
      v1::AdvanceRequest request;
      request.set_session_id(h.id);
      request.set_action_index(rng_.Uniform(3));
      request.set_observation_index(rng_.Uniform(2));
      v1::AdvanceResponse r;
      grpc::Status s = stub_->Advance(Context(h.token).get(), request, &r);
      Record("advance", s, {StatusCode::OK, StatusCode::FAILED_PRECONDITION}, t0);
    } else if (op < 67) {  // advance with an action out of range
      v1::AdvanceRequest request;
      request.set_session_id(h.id);
      request.set_action_index(99);
      request.set_observation_index(0);
      v1::AdvanceResponse r;
      Record("advance-invalid", stub_->Advance(Context(h.token).get(), request, &r),
             {StatusCode::INVALID_ARGUMENT}, t0);
    } else if (op < 72) {  // someone else's token
      v1::GetBeliefRequest request;
      request.set_session_id(h.id);
      v1::Belief r;
      Record("belief-wrong-token",
             stub_->GetBelief(Context("0123456789abcdef0123456789abcdef").get(), request, &r),
             {StatusCode::PERMISSION_DENIED}, t0);
    } else if (op < 82) {  // a stream cancelled after its first report
      v1::PlanStreamRequest request;
      request.mutable_plan()->set_session_id(h.id);
      request.mutable_plan()->mutable_time_budget()->set_nanos(200'000'000);
      request.mutable_report_interval()->set_nanos(10'000'000);
      auto context = Context(h.token);
      auto reader = stub_->PlanStream(context.get(), request);
      v1::PlanResponse r;
      if (reader->Read(&r)) context->TryCancel();
      while (reader->Read(&r)) {
      }
      Record("stream-cancelled", reader->Finish(),
             {StatusCode::OK, StatusCode::CANCELLED, StatusCode::FAILED_PRECONDITION}, t0);
    } else if (op < 92) {
      v1::GetBeliefRequest request;
      request.set_session_id(h.id);
      v1::Belief r;
      Record("belief", stub_->GetBelief(Context(h.token).get(), request, &r), {StatusCode::OK},
             t0);
    } else {
      Delete(h);
      sessions_.erase(sessions_.begin() + pick);
    }
  }

  std::unique_ptr<v1::Planner::StubInterface> stub_;
  pomcpe::Rng rng_;
  Totals* totals_;
  std::vector<Handle> sessions_;
  int64_t calls_ = 0, unexpected_ = 0;
  std::vector<double> latency_;
  std::map<std::string, int64_t> codes_;
  std::vector<std::string> examples_;
};

}  // namespace

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  const int threads = absl::GetFlag(FLAGS_threads), calls = absl::GetFlag(FLAGS_calls);
  if (threads < 1 || threads > 1024 || calls < 1 || calls > 100000) {
    std::cerr << "pomcpe-soak: --threads in [1, 1024], --calls in [1, 100000]\n";
    return 2;
  }
  auto channel = grpc::CreateChannel(absl::GetFlag(FLAGS_server),
                                     grpc::InsecureChannelCredentials());
  Totals totals;
  const auto start = Clock::now();
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) {
    pool.emplace_back([&, i] {
      Worker(channel, absl::GetFlag(FLAGS_seed) * 1000 + i, &totals).Run(calls);
    });
  }
  for (std::thread& t : pool) t.join();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  auto pct = [&](double p) { return pomcpe::Percentile(totals.latency_ms, p); };
  std::cout << absl::StrFormat(
      "{\"threads\":%d,\"calls\":%d,\"unexpected\":%d,\"wall_s\":%.1f,"
      "\"latency_p50_ms\":%.2f,\"latency_p99_ms\":%.2f,\"latency_max_ms\":%.2f}\n",
      threads, totals.calls, totals.unexpected, wall, pct(0.5), pct(0.99),
      pct(1.0));
  for (const auto& [k, v] : totals.by_code) std::cerr << "  " << k << ": " << v << "\n";
  for (const std::string& e : totals.examples) std::cerr << "unexpected: " << e << "\n";
  return totals.unexpected == 0 ? 0 : 1;
}
