// Copyright 2026 The pomcpe Authors.
//
// pomcpe-load: N concurrent sessions against a running server, each looping
// Plan(time budget) / Advance for R rounds, as remote agents would. Reports
//  - deadline overshoot: p50 / p99 / max of (a Plan's wall time at the
//    client - its budget), also without each session's first Plan (the
//    steady state), and the p50 / p99 wall time of an Advance;
//  - RPC overhead: the p50 wall time of a 1-simulation Plan over gRPC minus
//    the p50 of the same Plan in this process (same domain, options, seed);
//  - throughput (Plans and simulations per second), errors by status code,
//    and the server's RSS before, at its peak and 1.5 s after the sessions
//    are deleted (from /proc, with --server_pid).
//  - with --deadline_ms=D: each Plan also carries a gRPC deadline D ms after
//    it is sent (give a --budget_ms longer than D): how many answers missed
//    it, and p50 / p99 of (a Plan's wall time - D), negative when early.
// As a table, or one JSON object with --json. Loopback only (the server
// must be on 127.0.0.1, ::1 or localhost), bounded by --rounds and by
// --max_seconds.
//
//   build/bin/pomcpe-load --server=127.0.0.1:50051 --sessions=32 --rounds=20
//     --budget_ms=50 --server_pid=$(pgrep pomcpe-server)

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/base/thread_annotations.h"
#include "bench/sample_stats.h"
#include "pomcpe/client/connection.h"
#include "domains/registry.h"
#include "grpcpp/grpcpp.h"
#include "planner/planner.h"
#include "port/mutex.h"
#include "port/provenance.h"
#include "port/usage.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "server/planner_config.h"
#include "store/session_store.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "host:port of the server (loopback only)");
ABSL_FLAG(int, sessions, 8, "concurrent sessions, one client thread each");
ABSL_FLAG(int, rounds, 20, "Plan / Advance rounds per session");
ABSL_FLAG(int, budget_ms, 50, "time budget of each Plan");
ABSL_FLAG(int, deadline_ms, 0,
          "> 0: each Plan's gRPC deadline, this long after it is sent (measures "
          "--deadline_margin; give a longer --budget_ms)");
ABSL_FLAG(std::string, domain, "long_hallway", "domain of every session");
ABSL_FLAG(std::string, params, "", "domain parameters");
ABSL_FLAG(std::string, algorithm, "pomcpe", "pomcp or pomcpe");
ABSL_FLAG(int, particles, 1000, "root particles per session");
ABSL_FLAG(std::string, leaf_value, "rollout",
          "every session's leaf value (PlannerConfig.leaf_value); the load tables in "
          "docs/performance.md were measured with rollouts, empty for the server's default");
ABSL_FLAG(int, overhead_samples, 500,
          "1-simulation Plans timed over gRPC and in process (0: skip)");
ABSL_FLAG(int, server_pid, 0, "the server's process id, to report its RSS (0: not reported)");
ABSL_FLAG(int, max_seconds, 600, "stop every session after this long");
ABSL_FLAG(bool, json, false, "print one JSON object instead of a table");
ABSL_FLAG(bool, overshoot_samples, false,
          "with --json: also list every Plan's overshoot past its budget (ms), for scripts/plot");
ABSL_FLAG(std::string, store, "",
          "with --idle_sessions: the server's --session_store (sqlite:PATH, redis://...), to "
          "report the records it holds and their bytes per session");
ABSL_FLAG(int, restores, 0,
          "instead of the load: create this many sessions on --server, take 3 steps in each, "
          "then time each one's first call on --restore_server (a replica on the same store, "
          "which loads it) and a second call there");
ABSL_FLAG(std::string, restore_server, "", "with --restores: host:port of the other replica");
ABSL_FLAG(int, idle_sessions, 0,
          "instead of the load: create this many sessions, never plan, and report the "
          "server's RSS per session (needs --server_pid), then delete them");

namespace {

namespace v1 = ::pomcpe::v1;
using Clock = std::chrono::steady_clock;

// The end of every JSON line: where it came from (port/provenance.h).
std::string ProvenanceJson() {
  const pomcpe::Provenance here = pomcpe::CurrentProvenance();
  return absl::StrFormat(", \"commit\": \"%s\", \"host\": \"%s\", \"date\": \"%s\", \"cpus\": %d",
                         here.commit, here.host, here.date, here.cpus);
}
using ::pomcpe::Percentile;

// VmRSS or VmHWM of a process, in MiB; 0 when it cannot be read.
double ProcMiB(int pid, const std::string& field) {
  if (pid <= 0) return 0.0;
  std::ifstream in(absl::StrCat("/proc/", pid, "/status"));
  std::string line;
  while (std::getline(in, line)) {
    if (absl::StartsWith(line, field + ":")) {
      return std::strtod(line.c_str() + field.size() + 1, nullptr) / 1024.0;
    }
  }
  return 0.0;
}

bool IsLoopback(const std::string& address) {
  return absl::StartsWith(address, "127.") || absl::StartsWith(address, "localhost:") ||
         absl::StartsWith(address, "[::1]:") || absl::StartsWith(address, "ipv4:127.");
}

v1::CreateSessionRequest SessionRequest(uint64_t seed) {
  v1::CreateSessionRequest request;
  request.set_domain(absl::GetFlag(FLAGS_domain));
  request.set_params(absl::GetFlag(FLAGS_params));
  request.mutable_planner()->set_algorithm(absl::GetFlag(FLAGS_algorithm) == "pomcp"
                                               ? v1::POMCP
                                               : v1::POMCPE);
  request.mutable_planner()->set_particles(absl::GetFlag(FLAGS_particles));
  request.mutable_planner()->set_seed(seed);
  request.mutable_planner()->set_leaf_value(absl::GetFlag(FLAGS_leaf_value));
  return request;
}

// One connection per session, as separate agents would have. Calls wait
// for the connection: Debian's gRPC 1.51 can report a non-blocking
// connect(2) that is under way as failed (it reads errno after other calls,
// as grpc/grpc#35064 describes): about one run in 20 of 32 new connections
// here, as "failed to connect to all addresses ... No such file or
// directory". Failing fast would count that as the server's error; waiting
// reconnects after gRPC's 1 s backoff, within the deadline. Only a call on a
// channel that is not connected yet waits: CreateSession, which is not
// timed. No retries: an error is counted as one.
std::unique_ptr<pomcpe::Connection> Connect(const std::string& address) {
  pomcpe::ConnectionOptions options;
  options.address = address;
  options.own_connection = true;
  options.wait_for_server = true;
  options.timeout = absl::Milliseconds(absl::GetFlag(FLAGS_budget_ms)) + absl::Seconds(30);
  options.retry_for = absl::ZeroDuration();
  return *pomcpe::Connection::Open(options);
}

struct Totals {
  pomcpe::Mutex mu;
  std::vector<double> overshoot_ms ABSL_GUARDED_BY(mu);
  // The same without each session's first Plan, whose tree grows into fresh
  // memory while gRPC starts threads for the new calls: the steady state.
  std::vector<double> later_overshoot_ms ABSL_GUARDED_BY(mu);
  std::vector<double> search_overshoot_ms ABSL_GUARDED_BY(mu);  // the server's own elapsed
  std::vector<double> advance_ms ABSL_GUARDED_BY(mu);  // an Advance's wall time
  // With --deadline_ms: wall time - deadline of every Plan, answered or not.
  std::vector<double> lateness_ms ABSL_GUARDED_BY(mu);
  int64_t deadline_missed ABSL_GUARDED_BY(mu) = 0;
  int64_t plans ABSL_GUARDED_BY(mu) = 0;
  int64_t simulations ABSL_GUARDED_BY(mu) = 0;
  std::map<std::string, int64_t> errors ABSL_GUARDED_BY(mu);

  void Error(const std::string& what, const grpc::Status& s) {
    pomcpe::MutexLock lock(&mu);
    ++errors[absl::StrCat(what, ": ", s.error_code(), " ", s.error_message())];
  }
};

// One agent: plays episodes in its own copy of the world, asking the server
// for each action.
void RunSession(pomcpe::Connection* client, const pomcpe::Model& world, int index,
                Clock::time_point stop_at, Totals* totals) {
  const absl::Duration budget = absl::Milliseconds(absl::GetFlag(FLAGS_budget_ms));
  pomcpe::Rng rng(pomcpe::DeriveSeed(1, static_cast<uint64_t>(index)));
  std::string id, token;
  pomcpe::State state = 0;
  bool first_plan = true;  // the next Plan is its session's first
  auto start_episode = [&]() -> bool {
    v1::Session session;
    grpc::Status s = client->api().CreateSession(client->Context().get(),
                                         SessionRequest(rng.Next() % 1000000), &session);
    if (!s.ok()) {
      totals->Error("CreateSession", s);
      return false;
    }
    id = session.session_id();
    token = session.session_token();
    first_plan = true;
    state = world.SampleInitialState(rng);
    return true;
  };
  auto end_episode = [&] {
    v1::DeleteSessionRequest request;
    request.set_session_id(id);
    v1::DeleteSessionResponse response;
    grpc::Status s = client->api().DeleteSession(client->Context({token}).get(), request, &response);
    if (!s.ok()) totals->Error("DeleteSession", s);
    id.clear();
  };
  for (int round = 0; round < absl::GetFlag(FLAGS_rounds) && Clock::now() < stop_at; ++round) {
    if (id.empty() && !start_episode()) return;
    v1::PlanRequest plan;
    plan.set_session_id(id);
    plan.mutable_time_budget()->set_seconds(absl::ToInt64Seconds(budget));
    plan.mutable_time_budget()->set_nanos(
        static_cast<int32_t>(absl::ToInt64Nanoseconds(budget) % 1'000'000'000));
    v1::PlanResponse response;
    const int deadline_ms = absl::GetFlag(FLAGS_deadline_ms);
    std::unique_ptr<grpc::ClientContext> context = client->Context({token});
    const Clock::time_point sent = Clock::now();
    if (deadline_ms > 0) {
      context->set_deadline(std::chrono::system_clock::now() +
                            std::chrono::milliseconds(deadline_ms));
    }
    grpc::Status s = client->api().Plan(context.get(), plan, &response);
    const double wall_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
    if (deadline_ms > 0) {
      pomcpe::MutexLock lock(&totals->mu);
      totals->lateness_ms.push_back(wall_ms - deadline_ms);
      if (s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
        ++totals->deadline_missed;
        continue;
      }
    }
    if (!s.ok()) {
      totals->Error("Plan", s);
      continue;
    }
    {
      pomcpe::MutexLock lock(&totals->mu);
      const double overshoot_ms = wall_ms - absl::ToDoubleMilliseconds(budget);
      totals->overshoot_ms.push_back(overshoot_ms);
      if (!first_plan) totals->later_overshoot_ms.push_back(overshoot_ms);
      first_plan = false;
      totals->search_overshoot_ms.push_back(
          static_cast<double>(response.elapsed().seconds()) * 1e3 +
          static_cast<double>(response.elapsed().nanos()) / 1e6 -
          absl::ToDoubleMilliseconds(budget));
      ++totals->plans;
      totals->simulations += response.simulations();
    }
    const pomcpe::StepResult step = world.Step(state, response.best_action(), rng);
    v1::AdvanceRequest advance;
    advance.set_session_id(id);
    advance.set_action_index(response.best_action());
    advance.set_observation_index(step.observation);
    v1::AdvanceResponse advanced;
    const Clock::time_point advance_sent = Clock::now();
    s = client->api().Advance(client->Context({token}).get(), advance, &advanced);
    if (!s.ok()) {
      totals->Error("Advance", s);
    } else {
      pomcpe::MutexLock lock(&totals->mu);
      totals->advance_ms.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - advance_sent).count());
    }
    state = step.next;
    if (!s.ok() || step.terminal || advanced.terminal()) end_episode();
  }
  if (!id.empty()) end_episode();
}

struct Overhead {
  double rpc_us = 0, in_process_us = 0;
};

// p50 of a 1-simulation Plan over gRPC and in process, on sessions created
// the same way.
Overhead MeasureOverhead(pomcpe::Connection* client,
                         std::shared_ptr<const pomcpe::Model> model, int samples,
                         Totals* totals) {
  Overhead out;
  v1::Session session;
  grpc::Status s = client->api().CreateSession(client->Context().get(), SessionRequest(1), &session);
  if (!s.ok()) {
    totals->Error("CreateSession", s);
    return out;
  }
  std::vector<double> rpc, local;
  v1::PlanRequest plan;
  plan.set_session_id(session.session_id());
  plan.set_max_simulations(1);
  for (int i = 0; i < samples; ++i) {
    v1::PlanResponse response;
    auto context = client->Context({session.session_token()});
    const Clock::time_point sent = Clock::now();
    s = client->api().Plan(context.get(), plan, &response);
    rpc.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
    if (!s.ok()) totals->Error("Plan(1)", s);
  }
  v1::DeleteSessionRequest del;
  del.set_session_id(session.session_id());
  v1::DeleteSessionResponse deleted;
  client->api().DeleteSession(client->Context({session.session_token()}).get(), del, &deleted);

  absl::StatusOr<pomcpe::PlannerOptions> options =
      pomcpe::OptionsFromConfig(SessionRequest(1).planner(), 10000000);
  if (!options.ok()) return out;
  absl::StatusOr<std::unique_ptr<pomcpe::Planner>> planner =
      pomcpe::Planner::Create(model, *options);
  if (!planner.ok()) return out;
  pomcpe::Budget budget;
  budget.simulations = 1;
  for (int i = 0; i < samples; ++i) {
    const Clock::time_point start = Clock::now();
    absl::StatusOr<pomcpe::PlanResult> result = (*planner)->Plan(budget);
    local.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    if (!result.ok()) break;
  }
  out.rpc_us = Percentile(rpc, 0.5);
  out.in_process_us = Percentile(local, 0.5);
  return out;
}

// The server's RSS once deleted sessions' memory has gone back: the server
// trims its heap in the background, at most once a second after deletions
// (SessionManager::Remove), so "after" is read 1.5 s after the last one.
double RssAfterDeletions(int pid) {
  if (pid <= 0) return 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  return ProcMiB(pid, "VmRSS");
}

// Memory of sessions that exist but do not plan: the server's RSS before,
// with `count` sessions, and after they are deleted.
int RunIdle(pomcpe::Connection* client, int count, int pid) {
  const double before = ProcMiB(pid, "VmRSS");
  std::vector<std::pair<std::string, std::string>> made;
  int errors = 0;
  for (int i = 0; i < count; ++i) {
    v1::Session session;
    grpc::Status s = client->api().CreateSession(client->Context().get(),
                                         SessionRequest(static_cast<uint64_t>(i)), &session);
    if (!s.ok()) {
      if (++errors <= 3) std::cerr << "CreateSession: " << s.error_message() << "\n";
      continue;
    }
    made.emplace_back(session.session_id(), session.session_token());
  }
  const double with = ProcMiB(pid, "VmRSS");
  pomcpe::SessionStore::Usage stored;
  if (const std::string spec = absl::GetFlag(FLAGS_store); !spec.empty()) {
    absl::StatusOr<std::unique_ptr<pomcpe::SessionStore>> store =
        pomcpe::OpenSessionStore(spec, {});
    absl::StatusOr<pomcpe::SessionStore::Usage> usage =
        store.ok() && *store != nullptr ? (*store)->Measure()
                                        : absl::StatusOr<pomcpe::SessionStore::Usage>(
                                              absl::InvalidArgumentError("no store"));
    if (usage.ok()) {
      stored = *usage;
    } else {
      std::cerr << "--store " << spec << ": " << usage.status() << "\n";
      ++errors;
    }
  }
  for (const auto& [id, token] : made) {
    v1::DeleteSessionRequest request;
    request.set_session_id(id);
    v1::DeleteSessionResponse response;
    client->api().DeleteSession(client->Context({token}).get(), request, &response);
  }
  const double after = RssAfterDeletions(pid);
  const double per = made.empty() ? 0.0 : (with - before) * 1024.0 / made.size();
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << absl::StrFormat(
        "{\"idle_sessions\": %d, \"domain\": \"%s\", \"particles\": %d, \"errors\": %d, "
        "\"server_rss_before_mib\": %.1f, \"server_rss_with_sessions_mib\": %.1f, "
        "\"server_rss_after_delete_mib\": %.1f, \"kib_per_session\": %.2f, "
        "\"store_records\": %d, \"store_bytes_per_session\": %.0f%s}\n",
        made.size(), absl::GetFlag(FLAGS_domain), absl::GetFlag(FLAGS_particles), errors, before,
        with, after, per, stored.records,
        stored.records > 0 ? static_cast<double>(stored.bytes) / stored.records : 0.0,
        ProvenanceJson());
  } else {
    std::cout << absl::StrFormat(
        "%d idle %s sessions (%d particles): server RSS %.1f MiB before, %.1f MiB with them "
        "(%.2f KiB each), %.1f MiB after deleting them; %d errors\n",
        made.size(), absl::GetFlag(FLAGS_domain), absl::GetFlag(FLAGS_particles), before, with,
        per, after, errors);
  }
  return errors == 0 ? 0 : 1;
}

// What a restore costs: sessions made and advanced on one replica, then
// called on another that must load them from the shared store (the record
// read, the model and planner rebuilt, the particles restored) before it
// answers; a second call there is the same call without the restore.
int RunRestores(pomcpe::Connection* origin, pomcpe::Connection* other, const pomcpe::Model& world,
                int count) {
  std::vector<double> first_ms, second_ms;
  int errors = 0;
  pomcpe::Rng rng(7);
  for (int i = 0; i < count; ++i) {
    v1::Session session;
    grpc::Status s = origin->api().CreateSession(origin->Context().get(),
                                           SessionRequest(static_cast<uint64_t>(i)), &session);
    if (!s.ok()) {
      if (++errors <= 3) std::cerr << "CreateSession: " << s.error_message() << "\n";
      continue;
    }
    const std::string& token = session.session_token();
    pomcpe::State state = world.SampleInitialState(rng);
    for (int step = 0; step < 3 && s.ok(); ++step) {
      v1::PlanRequest plan;
      plan.set_session_id(session.session_id());
      plan.set_max_simulations(100);
      v1::PlanResponse planned;
      s = origin->api().Plan(origin->Context({token}).get(), plan, &planned);
      if (!s.ok()) break;
      const pomcpe::StepResult result = world.Step(state, planned.best_action(), rng);
      state = result.next;
      v1::AdvanceRequest advance;
      advance.set_session_id(session.session_id());
      advance.set_action_index(planned.best_action());
      advance.set_observation_index(result.observation);
      advance.set_step(step);
      v1::AdvanceResponse advanced;
      s = origin->api().Advance(origin->Context({token}).get(), advance, &advanced);
      if (result.terminal) break;
    }
    v1::GetBeliefRequest belief;
    belief.set_session_id(session.session_id());
    for (std::vector<double>* samples : {&first_ms, &second_ms}) {
      v1::Belief answer;
      const Clock::time_point sent = Clock::now();
      grpc::Status b = other->api().GetBelief(other->Context({token}).get(), belief, &answer);
      samples->push_back(std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
      if (!b.ok()) s = b;
    }
    if (!s.ok() && ++errors <= 3) std::cerr << "restore: " << s.error_message() << "\n";
    v1::DeleteSessionRequest del;
    del.set_session_id(session.session_id());
    v1::DeleteSessionResponse deleted;
    origin->api().DeleteSession(origin->Context({token}).get(), del, &deleted);
  }
  const double first = Percentile(first_ms, 0.5), second = Percentile(second_ms, 0.5);
  std::cout << absl::StrFormat(
      "{\"restores\": %d, \"particles\": %d, \"errors\": %d, \"restoring_call_p50_ms\": %.3f, "
      "\"restoring_call_p99_ms\": %.3f, \"plain_call_p50_ms\": %.3f, \"restore_p50_ms\": %.3f%s}\n",
      first_ms.size(), absl::GetFlag(FLAGS_particles), errors, first,
      Percentile(first_ms, 0.99), second, first - second, ProvenanceJson());
  return errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  pomcpe::SetUsage(
      "pomcpe-load --server=127.0.0.1:PORT [--sessions=N --rounds=R --budget_ms=B --json]");
  absl::ParseCommandLine(argc, argv);
  const std::string address = absl::GetFlag(FLAGS_server);
  if (!IsLoopback(address)) {
    std::cerr << "pomcpe-load: --server must be a loopback address (127.x.x.x, [::1], "
                 "localhost), got "
              << address << "\n";
    return 2;
  }
  const int sessions = absl::GetFlag(FLAGS_sessions);
  if (sessions < 1 || sessions > 1024 || absl::GetFlag(FLAGS_rounds) < 1 ||
      absl::GetFlag(FLAGS_budget_ms) < 1) {
    std::cerr << "pomcpe-load: --sessions must be in [1, 1024], --rounds and --budget_ms >= 1\n";
    return 2;
  }
  absl::StatusOr<std::unique_ptr<pomcpe::Model>> made =
      pomcpe::MakeModel(absl::GetFlag(FLAGS_domain), absl::GetFlag(FLAGS_params));
  if (!made.ok()) {
    std::cerr << "pomcpe-load: " << made.status() << "\n";
    return 2;
  }
  std::shared_ptr<const pomcpe::Model> model(*std::move(made));
  std::vector<std::unique_ptr<pomcpe::Connection>> clients;
  for (int i = 0; i < sessions; ++i) clients.push_back(Connect(address));
  const int pid = absl::GetFlag(FLAGS_server_pid);
  if (absl::GetFlag(FLAGS_idle_sessions) > 0) {
    if (pid <= 0) {
      std::cerr << "pomcpe-load: --idle_sessions needs --server_pid\n";
      return 2;
    }
    return RunIdle(clients[0].get(), absl::GetFlag(FLAGS_idle_sessions), pid);
  }
  if (absl::GetFlag(FLAGS_restores) > 0) {
    const std::string other = absl::GetFlag(FLAGS_restore_server);
    if (!IsLoopback(other)) {
      std::cerr << "pomcpe-load: --restores needs --restore_server, a loopback address\n";
      return 2;
    }
    std::unique_ptr<pomcpe::Connection> second = Connect(other);
    return RunRestores(clients[0].get(), second.get(), *model, absl::GetFlag(FLAGS_restores));
  }
  const double rss_before = ProcMiB(pid, "VmRSS");
  Totals totals;
  const Overhead overhead =
      absl::GetFlag(FLAGS_overhead_samples) > 0
          ? MeasureOverhead(clients[0].get(), model, absl::GetFlag(FLAGS_overhead_samples),
                            &totals)
          : Overhead();

  const Clock::time_point start = Clock::now();
  const Clock::time_point stop_at = start + std::chrono::seconds(absl::GetFlag(FLAGS_max_seconds));
  std::vector<std::thread> threads;
  for (int i = 0; i < sessions; ++i) {
    threads.emplace_back(RunSession, clients[i].get(), std::cref(*model), i, stop_at, &totals);
  }
  double rss_peak_during = 0;
  std::atomic<bool> done{false};
  std::thread sampler([&] {
    while (!done.load()) {
      rss_peak_during = std::max(rss_peak_during, ProcMiB(pid, "VmRSS"));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  for (std::thread& t : threads) t.join();
  done = true;
  sampler.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double rss_after = RssAfterDeletions(pid);

  pomcpe::MutexLock lock(&totals.mu);
  int64_t errors = 0;
  for (const auto& [what, n] : totals.errors) errors += n;
  const double p50 = Percentile(totals.overshoot_ms, 0.5);
  const double p99 = Percentile(totals.overshoot_ms, 0.99);
  // The search's own elapsed time (PlanResponse.elapsed, from when the
  // planner started) less the budget: what the search overshot, without the
  // network, the queueing before the planner and the client's scheduling.
  const double search_p50 = Percentile(totals.search_overshoot_ms, 0.5);
  const double search_p99 = Percentile(totals.search_overshoot_ms, 0.99);
  const double max = totals.overshoot_ms.empty()
                         ? 0.0
                         : *std::max_element(totals.overshoot_ms.begin(),
                                             totals.overshoot_ms.end());
  const double later_p99 = Percentile(totals.later_overshoot_ms, 0.99);
  const double advance_p50 = Percentile(totals.advance_ms, 0.5);
  const double advance_p99 = Percentile(totals.advance_ms, 0.99);
  const double overhead_us = overhead.rpc_us - overhead.in_process_us;
  const double lateness_p50 = Percentile(totals.lateness_ms, 0.5);
  const double lateness_p99 = Percentile(totals.lateness_ms, 0.99);
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << absl::StrFormat(
        "{\"sessions\": %d, \"rounds\": %d, \"budget_ms\": %d, \"domain\": \"%s\", "
        "\"plans\": %d, \"errors\": %d, \"overshoot_p50_ms\": %.3f, \"overshoot_p99_ms\": %.3f, "
        "\"overshoot_max_ms\": %.3f, \"overshoot_p99_after_first_plan_ms\": %.3f, "
        "\"search_overshoot_p50_ms\": %.3f, "
        "\"search_overshoot_p99_ms\": %.3f, \"advance_p50_ms\": %.3f, "
        "\"advance_p99_ms\": %.3f, \"plans_per_sec\": %.1f, \"sims_per_sec\": %.0f, "
        "\"rpc_plan1_p50_us\": %.1f, \"in_process_plan1_p50_us\": %.1f, "
        "\"rpc_overhead_p50_us\": %.1f, \"server_rss_before_mib\": %.1f, "
        "\"server_rss_peak_mib\": %.1f, \"server_rss_after_mib\": %.1f, \"seconds\": %.2f, "
        "\"deadline_ms\": %d, \"deadline_missed\": %d, \"lateness_p50_ms\": %.3f, "
        "\"lateness_p99_ms\": %.3f%s%s}\n",
        sessions, absl::GetFlag(FLAGS_rounds), absl::GetFlag(FLAGS_budget_ms),
        absl::GetFlag(FLAGS_domain), totals.plans, errors, p50, p99, max, later_p99, search_p50,
        search_p99,
        advance_p50, advance_p99, static_cast<double>(totals.plans) / seconds,
        static_cast<double>(totals.simulations) / seconds, overhead.rpc_us,
        overhead.in_process_us, overhead_us, rss_before, rss_peak_during, rss_after, seconds,
        absl::GetFlag(FLAGS_deadline_ms), totals.deadline_missed, lateness_p50, lateness_p99,
        ProvenanceJson(),
        absl::GetFlag(FLAGS_overshoot_samples)
            ? absl::StrCat(", \"overshoot_ms\": [",
                           absl::StrJoin(totals.overshoot_ms, ", ",
                                         [](std::string* out, double ms) {
                                           absl::StrAppendFormat(out, "%.3f", ms);
                                         }),
                           "]")
            : std::string());
  } else {
    std::cout << absl::StrFormat(
        "%8s %6s %6s %6s %6s  %9s %9s %9s %10s %11s  %8s %10s  %9s  %s\n", "sessions",
        "rounds", "budget", "plans", "errors", "over p50", "over p99", "over max", "search p99",
        "advance p99", "plans/s", "sims/s",
        "rpc ovh", "server RSS MiB before/peak/after");
    std::cout << absl::StrFormat(
        "%8d %6d %4dms %6d %6d  %7.3fms %7.3fms %7.3fms %8.3fms %9.3fms  %8.1f %10.0f  %7.1fus  "
        "%.1f / %.1f / %.1f\n",
        sessions, absl::GetFlag(FLAGS_rounds), absl::GetFlag(FLAGS_budget_ms), totals.plans,
        errors, p50, p99, max, search_p99, advance_p99, static_cast<double>(totals.plans) / seconds,
        static_cast<double>(totals.simulations) / seconds, overhead_us, rss_before,
        rss_peak_during, rss_after);
    std::cout << absl::StrFormat("overshoot p99 without each session's first Plan: %.3fms\n",
                                 later_p99);
    if (absl::GetFlag(FLAGS_deadline_ms) > 0) {
      std::cout << absl::StrFormat(
          "deadline %dms: %d of %d Plans missed it; wall time - deadline p50 %.3fms, p99 %.3fms\n",
          absl::GetFlag(FLAGS_deadline_ms), totals.deadline_missed, totals.lateness_ms.size(),
          lateness_p50, lateness_p99);
    }
    if (overhead.rpc_us > 0) {
      std::cout << absl::StrFormat(
          "1-simulation Plan p50: %.1f us over gRPC, %.1f us in process\n", overhead.rpc_us,
          overhead.in_process_us);
    }
  }
  for (const auto& [what, n] : totals.errors) std::cerr << n << " x " << what << "\n";
  return errors == 0 ? 0 : 1;
}
