// Copyright 2026 The pomcpe Authors.

#include "server/service.h"

#include "port/quote.h"
#include "server/access.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "domains/registry.h"
#include "server/planner_config.h"
#include "server/tree_message.h"
#include "google/protobuf/util/time_util.h"

namespace pomcpe {
namespace {

using google::protobuf::util::TimeUtil;

grpc::Status ToGrpc(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

grpc::Status Invalid(const std::string& message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, message);
}

// A refusal at one of the server's limits: RESOURCE_EXHAUSTED, or a message
// naming a limit (every such message says "limit" or names its --max_ flag).
bool AtALimit(const grpc::Status& status) {
  if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) return true;
  if (status.error_code() != grpc::StatusCode::INVALID_ARGUMENT) return false;
  const std::string& m = status.error_message();
  return m.find("limit") != std::string::npos || m.find("--max_") != std::string::npos;
}

// One structured line per RPC on stderr when verbosity > 0, and for every
// refusal at a limit: an operator sees what clients ask beyond them.
class RpcLog {
 public:
  RpcLog(int verbosity, const char* method, const std::string& session)
      : verbosity_(verbosity), method_(method), session_(session),
        start_(std::chrono::steady_clock::now()) {}
  grpc::Status Done(grpc::Status status) {
    if (verbosity_ > 0 || AtALimit(status)) {
      const double ms = std::chrono::duration<double, std::milli>(
                            std::chrono::steady_clock::now() - start_)
                            .count();
      // The session id is the client's text: quoted, so that it cannot
      // forge a line (messages quote client text themselves).
      std::fprintf(stderr, "rpc method=%s session=%s code=%d duration_ms=%.3f%s%s\n", method_,
                   session_.empty() ? "-" : Quote(session_).c_str(), status.error_code(), ms,
                   status.ok() ? "" : " error=", absl::CHexEscape(status.error_message()).c_str());
    }
    return status;
  }

 private:
  int verbosity_;
  const char* method_;
  std::string session_;
  std::chrono::steady_clock::time_point start_;
};

constexpr int kMaxListedObservations = 10000;

std::string NameList(const Model& model, bool actions) {
  const int n = actions ? model.num_actions() : model.num_observations();
  std::vector<std::string> names;
  for (int i = 0; i < n && i < 24; ++i) {
    names.push_back(actions ? model.ActionName(i) : model.ObservationName(i));
  }
  std::string list = absl::StrJoin(names, ", ");
  if (n > 24) absl::StrAppend(&list, ", ... (", n, " in all)");
  return list;
}

void Describe(const Model& model, const std::string& domain, const std::string& params,
              v1::DomainDescription* out) {
  out->set_domain(domain);
  out->set_params(params);
  out->set_num_states(model.num_states());
  for (int a = 0; a < model.num_actions(); ++a) out->add_action_names(model.ActionName(a));
  out->set_num_observations(model.num_observations());
  // A plugin's observation space may have millions of values (LaserTag's
  // eight laser readings): listing them would make a reply of gigabytes.
  if (model.num_observations() <= kMaxListedObservations) {
    for (int o = 0; o < model.num_observations(); ++o) {
      out->add_observation_names(model.ObservationName(o));
    }
  }
  out->set_discount(model.discount());
  out->set_min_reward(model.min_reward());
  out->set_max_reward(model.max_reward());
  out->set_episodic(model.episodic());
  constexpr int64_t kMaxStateNames = 10000;
  if (model.enumerable() && model.num_states() <= kMaxStateNames) {
    for (State s : model.States()) out->add_state_names(model.StateToString(s));
  }
}

void FillBelief(const Planner& planner, int top_k, v1::Belief* out) {
  const BeliefSummary b = planner.Belief(top_k);
  out->set_entropy(b.entropy);
  out->set_particles(b.particles);
  out->set_distinct_states(b.distinct_states);
  for (const BeliefSummary::Entry& e : b.top) {
    v1::BeliefState* s = out->add_top();
    s->set_state(e.state);
    s->set_name(e.name);
    s->set_probability(e.probability);
  }
}

void FillPlan(const Model& model, const PlanResult& r, v1::PlanResponse* out) {
  out->set_best_action(r.best_action);
  out->set_best_action_name(r.best_action >= 0 ? model.ActionName(r.best_action) : "");
  out->clear_actions();
  for (const ActionStats& a : r.actions) {
    v1::ActionStatistics* s = out->add_actions();
    s->set_action(a.action);
    s->set_name(model.ActionName(a.action));
    s->set_visits(a.visits);
    s->set_q(a.q);
    s->set_dh(a.dh);
    s->set_max_dh(a.max_dh);
  }
  out->set_simulations(r.simulations);
  *out->mutable_elapsed() = TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(r.elapsed));
  out->set_nodes(r.nodes);
  out->set_max_depth(r.max_depth);
  out->set_stopped_early(r.stopped_early);
  out->set_tree_full(r.tree_full);
}

// Validates a PlanRequest's budget against the limits.
absl::StatusOr<Budget> ToBudget(const v1::PlanRequest& request, const ServiceLimits& limits) {
  Budget budget;
  const google::protobuf::Duration& d = request.time_budget();
  if (d.seconds() < 0 || d.nanos() < 0) {
    return absl::InvalidArgumentError("time_budget must not be negative");
  }
  budget.time = absl::Seconds(d.seconds()) + absl::Nanoseconds(d.nanos());
  if (budget.time > limits.max_budget) {
    return absl::InvalidArgumentError(absl::StrCat(
        "time_budget ", absl::FormatDuration(budget.time), " exceeds the server's --max_budget of ",
        absl::FormatDuration(limits.max_budget)));
  }
  if (request.max_simulations() < 0 || request.max_simulations() > limits.max_simulations) {
    return absl::InvalidArgumentError(absl::StrCat("max_simulations must be in [0, ",
                                                   limits.max_simulations, "], got ",
                                                   request.max_simulations()));
  }
  budget.simulations = request.max_simulations();
  if (budget.simulations == 0 && budget.time == absl::ZeroDuration()) {
    return absl::InvalidArgumentError(
        "the budget needs a positive time_budget and/or max_simulations");
  }
  return budget;
}

// When the search must end for the answer to reach the caller before its
// deadline: `margin` before it, or a fifth of the time left if that is less.
// A fifth, not less: beside two CPU hogs, 8 sessions with 100 ms deadlines
// missed 3.9 % of them at a tenth and none at a fifth
// (docs/decisions/0007-deadline-margin.md).
absl::Time Deadline(const grpc::ServerContext& context, absl::Duration margin) {
  const auto deadline = context.deadline();
  if (deadline == std::chrono::system_clock::time_point::max()) return absl::InfiniteFuture();
  const absl::Time end = absl::FromChrono(deadline);
  margin = std::min(margin, (end - absl::Now()) / 5);
  return end - std::max(margin, absl::ZeroDuration());
}

// DEADLINE_EXCEEDED (or CANCELLED) when the caller can no longer get an
// answer: a call that waited that long for its session does nothing, so a
// client that gave up can retry without its first try landing late.
absl::Status Late(const grpc::ServerContext& context) {
  // A passed deadline cancels the call too: it is named first.
  if (context.deadline() <= std::chrono::system_clock::now()) {
    return absl::DeadlineExceededError(
        "the call's deadline passed while it waited for the session; nothing was done");
  }
  if (context.IsCancelled()) return absl::CancelledError("the caller cancelled the call");
  return absl::OkStatus();
}

// Takes the session's lock for a call. While another call holds it, waits
// at most until the call's deadline or its cancellation: a call that would
// get the session too late to answer neither waits on (keeping its thread)
// nor does anything once it gets it.
bool WaitForSession(const grpc::ServerContext& context, Session& s)
    ABSL_EXCLUSIVE_TRYLOCK_FUNCTION(true, s.mu) {
  const auto deadline = context.deadline();
  const absl::Time end = deadline == std::chrono::system_clock::time_point::max()
                             ? absl::InfiniteFuture()
                             : absl::FromChrono(deadline);
  return s.mu.LockUntil(end, [&] { return context.IsCancelled(); });
}

// Why WaitForSession gave up.
grpc::Status GaveUpWaiting(const grpc::ServerContext& context) {
  absl::Status late = Late(context);
  if (late.ok()) late = absl::DeadlineExceededError("the call's deadline passed");
  return ToGrpc(late);
}

// A search with a time budget that had a core for less than half of it was
// starved (more searches than cores): it says so, as one the deadline cut.
bool Starved(absl::Duration budget_time, absl::Duration on_core) {
  return budget_time > absl::ZeroDuration() && on_core < budget_time / 2;
}

absl::StatusOr<int> Resolve(const Model& model, bool action, bool by_name,
                            const std::string& name, int index) {
  const int n = action ? model.num_actions() : model.num_observations();
  const char* what = action ? "action" : "observation";
  if (by_name) {
    if (action) {
      for (int i = 0; i < n; ++i) {
        if (model.ActionName(i) == name) return i;
      }
    } else if (const int o = model.ObservationIndex(name); o >= 0 && o < n) {
      return o;
    }
    return absl::InvalidArgumentError(absl::StrCat("unknown ", what, " ", Quote(name),
                                                   "; allowed: ", NameList(model, action)));
  }
  if (index < 0 || index >= n) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, "_index ", index, " out of range [0, ", n, ")"));
  }
  return index;
}

// What a model load asks as it goes (PomdpLimits::interrupted): a model
// that takes long to load is CPU work like a search, so it takes a core
// (from the first poll on: small models never wait for one) and yields it
// in turns; it stops when the caller leaves (SIGTERM's grace ends by
// cancelling every call), when the call's deadline passes, or after the
// server's --max_model_load_time.
class LoadGuard {
 public:
  LoadGuard(const grpc::ServerContext& context, CpuSlots* slots, absl::Duration max_time)
      : context_(context), slots_(slots), started_(absl::Now()), max_time_(max_time) {}

  absl::Status operator()() {
    const absl::Time end = started_ + max_time_;
    if (!core_.has_value()) {
      const auto deadline = context_.deadline();
      const absl::Time call_end = deadline == std::chrono::system_clock::time_point::max()
                                      ? absl::InfiniteFuture()
                                      : absl::FromChrono(deadline);
      core_.emplace(slots_, std::min(end, call_end));
    } else {
      core_->Yield();
    }
    if (context_.deadline() <= std::chrono::system_clock::now()) {
      return absl::DeadlineExceededError(
          "the call's deadline passed while its model loaded; nothing was created");
    }
    if (context_.IsCancelled()) {
      return absl::CancelledError("the call was cancelled while its model loaded");
    }
    if (absl::Now() >= end) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "the model took longer to load than this server's limit of ",
          absl::FormatDuration(max_time_), " (--max_model_load_time)"));
    }
    return absl::OkStatus();
  }

  DurableSessions::Interrupted Function() {
    return [this] { return (*this)(); };
  }

 private:
  const grpc::ServerContext& context_;
  CpuSlots* const slots_;
  const absl::Time started_;
  const absl::Duration max_time_;
  std::optional<CpuSlots::Hold> core_;
};

int Cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

// Adds one turn of a search to the search so far: the turn's tree
// statistics replace the earlier ones (the tree carries them over), counts
// add up.
void AddTurn(const PlanResult& turn, PlanResult* search) {
  const int64_t simulations = search->simulations + turn.simulations;
  const int64_t model_steps = search->model_steps + turn.model_steps;
  const int max_depth = std::max(search->max_depth, turn.max_depth);
  const bool tree_full = search->tree_full || turn.tree_full;
  *search = turn;
  search->simulations = simulations;
  search->model_steps = model_steps;
  search->max_depth = max_depth;
  search->tree_full = tree_full;
}

}  // namespace

PlannerService::PlannerService(ServiceLimits limits)
    : limits_(limits),
      models_(limits.models),
      sessions_(limits.sessions, limits.store,
                [this](const v1::CreateSessionRequest& request,
                       const DurableSessions::Interrupted& interrupted) {
                  return Build(request, interrupted);
                }) {
  int slots = limits_.search_slots;
  if (slots == 0) slots = Cores();
  if (slots > 0) search_slots_ = std::make_unique<CpuSlots>(slots, limits_.search_slice);
  if (limits_.background_searches) search_workers_ = std::make_unique<SearchWorkers>();
  if (limits_.metrics != nullptr) {
    limits_.metrics->SetHeld([this] {
      ServerMetrics::Held held;
      for (const std::shared_ptr<Session>& s : sessions_.memory().List()) {
        ++held.sessions;
        held.tree_nodes += s->nodes.load(std::memory_order_relaxed);
      }
      held.models = models_.live();
      return held;
    });
  }
}

grpc::Status PlannerService::Serve(const grpc::ServerContext& context, const char* method,
                                   const std::string& session,
                                   absl::FunctionRef<grpc::Status()> handler) {
  const absl::Time began = absl::Now();
  RpcLog log(limits_.verbosity, method, session);
  grpc::Status status;
  if (absl::Status auth = CheckServerToken(context, limits_.auth_token); !auth.ok()) {
    status = ToGrpc(auth);
  } else {
    status = ForClient(handler());
  }
  if (limits_.metrics != nullptr) {
    limits_.metrics->Rpc(method, status.error_code(),
                         absl::ToDoubleSeconds(absl::Now() - began));
  }
  return log.Done(status);
}

grpc::Status PlannerService::ForClient(grpc::Status status) const {
  const SessionStore* store = sessions_.store();
  if (status.ok() || store == nullptr) return status;
  const std::string& name = store->name();
  if (status.error_message().find(name) == std::string::npos) return status;
  // The operator reads the whole message here; the client learns that the
  // store failed, not where the server keeps it (a file's path, a host).
  std::fprintf(stderr, "session store error: %s\n",
               absl::CHexEscape(status.error_message()).c_str());
  return grpc::Status(status.error_code(),
                      absl::StrReplaceAll(status.error_message(),
                                          {{name, "the server's session store"}}));
}

absl::Status PlannerService::Ready(const grpc::ServerContext& context, Session& s) {
  if (absl::Status late = Late(context); !late.ok()) return late;
  return sessions_.Sync(s);
}

grpc::Status PlannerService::LockForCall(const grpc::ServerContext& context, const std::string& id,
                                         std::shared_ptr<Session>* session) {
  absl::StatusOr<std::shared_ptr<Session>> found = FindForCaller(context, id);
  if (!found.ok()) return ToGrpc(found.status());
  Session& s = **found;
  if (!WaitForSession(context, s)) return GaveUpWaiting(context);
  if (absl::Status ready = Ready(context, s); !ready.ok()) {
    s.mu.Unlock();
    return ToGrpc(ready);
  }
  *session = *std::move(found);
  return grpc::Status::OK;
}

absl::StatusOr<PlanResult> PlannerService::Search(Session& session, Budget budget,
                                                  grpc::ServerContext* context,
                                                  CpuSlots::Hold* core,
                                                  absl::Duration* on_core) {
  Planner& planner = *session.planner;
  const absl::Time started = absl::Now();
  // Every turn counts the time from the same start.
  if (budget.started == absl::InfinitePast()) budget.started = started;
  const absl::Time time_end = budget.time > absl::ZeroDuration()
                                  ? budget.started + budget.time
                                  : absl::InfiniteFuture();
  const absl::Time end = std::min(time_end, budget.deadline);
  const int64_t simulations = budget.simulations;
  std::atomic<bool> turn_over{false};  // set by the hook, read after the turn
  budget.should_stop = [&] {
    // A deleted session's search is nobody's: it stops and frees the core.
    if (context->IsCancelled() || session.deleted.load(std::memory_order_relaxed)) return true;
    if (!core->TurnIsOver()) return false;
    turn_over = true;
    return true;
  };
  PlanResult search;
  while (true) {
    turn_over = false;
    if (simulations > 0) budget.simulations = simulations - search.simulations;
    absl::StatusOr<PlanResult> turn;
    if (search_workers_ != nullptr) {
      search_workers_->Run([&] { turn = planner.Plan(budget); });
    } else {
      turn = planner.Plan(budget);
    }
    if (!turn.ok()) return turn.status();
    *on_core += turn->elapsed;
    AddTurn(*turn, &search);
    // Ended by the planner itself (budget, deadline) or by the client.
    if (!turn_over) break;
    // Handed over: wait here, at this thread's priority, so that a deadline
    // passing in the queue is answered at once from the tree as it is.
    search.stopped_early = end == budget.deadline && end < time_end;
    if (!core->Requeue() || absl::Now() >= end) break;
    if (simulations > 0 && search.simulations >= simulations) break;
  }
  if (session.deleted.load(std::memory_order_relaxed)) {
    return absl::NotFoundError(
        absl::StrCat("session ", Quote(session.id), " was deleted while this call searched"));
  }
  if (context->IsCancelled()) search.stopped_early = true;
  search.elapsed = absl::Now() - started;
  return search;
}

grpc::Status PlannerService::ListDomains(grpc::ServerContext* context, const v1::ListDomainsRequest*,
                                         v1::ListDomainsResponse* response) {
  return Serve(*context, "ListDomains", "", [&]() -> grpc::Status {
    for (const DomainInfo& info : AllDomains()) {
      v1::DomainInfo* d = response->add_domains();
      d->set_name(info.name);
      d->set_description(info.description);
      for (const DomainParameter& p : info.parameters) {
        v1::DomainParameter* q = d->add_parameters();
        q->set_name(p.name);
        q->set_default_value(p.default_value);
        q->set_description(p.description);
      }
    }
    return grpc::Status::OK;
  });
}

grpc::Status PlannerService::DescribeDomain(grpc::ServerContext* context,
                                            const v1::DescribeDomainRequest* request,
                                            v1::DomainDescription* response) {
  return Serve(*context, "DescribeDomain", "", [&]() -> grpc::Status {
    LoadGuard guard(*context, search_slots_.get(), limits_.max_model_load_time);
    absl::StatusOr<std::shared_ptr<const Model>> model = models_.Load(
        request->domain(), request->params(), request->model_text(), guard.Function());
    if (!model.ok()) return ToGrpc(model.status());
    Describe(**model, request->domain(), request->params(), response);
    return grpc::Status::OK;
  });
}

absl::StatusOr<DurableSessions::Built> PlannerService::Build(
    const v1::CreateSessionRequest& request, const DurableSessions::Interrupted& interrupted) {
  DurableSessions::Built built;
  absl::StatusOr<std::shared_ptr<const Model>> model =
      models_.Load(request.domain(), request.params(), request.model_text(), interrupted,
                   &built.model_file_sha256);
  if (!model.ok()) return model.status();
  built.model = *std::move(model);
  absl::StatusOr<PlannerOptions> options =
      OptionsFromConfig(request.planner(), limits_.max_particles);
  if (!options.ok()) return options.status();
  options->max_nodes = limits_.max_nodes_per_session;
  const int max_threads = limits_.max_search_threads > 0 ? limits_.max_search_threads : Cores();
  if (options->search_threads > max_threads) {
    return absl::InvalidArgumentError(absl::StrCat(
        "planner.search_threads must be in [1, ", max_threads,
        "] on this server (--max_search_threads), got ", options->search_threads));
  }
  absl::StatusOr<std::unique_ptr<Planner>> planner =
      Planner::Create(built.model, *options, interrupted);
  if (!planner.ok()) return planner.status();
  built.planner = *std::move(planner);
  return built;
}

grpc::Status PlannerService::CreateSession(grpc::ServerContext* context,
                                           const v1::CreateSessionRequest* request,
                                           v1::Session* response) {
  return Serve(*context, "CreateSession", "", [&]() -> grpc::Status {
    LoadGuard guard(*context, search_slots_.get(), limits_.max_model_load_time);
    absl::StatusOr<DurableSessions::Created> created =
        sessions_.Create(*request, guard.Function());
    if (!created.ok()) return ToGrpc(created.status());
    Session& s = *created->session;
    MutexLock lock(&s.mu);
    response->set_session_id(s.id);
    response->set_session_token(created->token);
    Describe(*s.model, request->domain(), request->params(), response->mutable_domain());
    *response->mutable_planner() =
        ConfigFromOptions(s.planner->options(), request->planner().variant());
    response->set_steps(0);
    response->set_terminal(s.planner->terminal());
    response->set_nodes(s.planner->node_count());
    s.nodes.store(s.planner->node_count(), std::memory_order_relaxed);
    return grpc::Status::OK;
  });
}

absl::StatusOr<std::shared_ptr<Session>> PlannerService::FindForCaller(
    const grpc::ServerContext& context, const std::string& id) {
  LoadGuard guard(context, search_slots_.get(), limits_.max_model_load_time);
  return sessions_.Find(id, SessionTokens(context), guard.Function());
}

grpc::Status PlannerService::Plan(grpc::ServerContext* context, const v1::PlanRequest* request,
                                  v1::PlanResponse* response) {
  // The budget counts from here: time spent waiting for the session or for
  // a core is the caller's time too.
  const absl::Time arrived = absl::Now();
  return Serve(*context, "Plan", request->session_id(), [&]() -> grpc::Status {
    absl::StatusOr<Budget> budget = ToBudget(*request, limits_);
    if (!budget.ok()) return ToGrpc(budget.status());
    std::shared_ptr<Session> session;
    if (grpc::Status held = LockForCall(*context, request->session_id(), &session); !held.ok()) {
      return held;
    }
    Session& s = *session;
    MutexLock lock(&s.mu, std::adopt_lock);
    budget->deadline = Deadline(*context, limits_.deadline_margin);
    budget->started = arrived;
    const absl::Time end =
        std::min(budget->deadline, budget->time > absl::ZeroDuration() ? arrived + budget->time
                                                                       : absl::InfiniteFuture());
    const absl::Time asked = absl::Now();
    CpuSlots::Hold core(search_slots_.get(), end, /*urgent=*/false,
                        s.planner->options().search_threads);
    if (limits_.metrics != nullptr) {
      limits_.metrics->SearchSlotWait(absl::ToDoubleSeconds(absl::Now() - asked));
    }
    absl::Duration on_core;
    absl::StatusOr<PlanResult> result = Search(s, *budget, context, &core, &on_core);
    s.nodes.store(s.planner->node_count(), std::memory_order_relaxed);
    if (!result.ok()) return ToGrpc(result.status());
    result->stopped_early |= Starved(budget->time, on_core);
    if (limits_.metrics != nullptr) {
      limits_.metrics->Simulations(result->simulations);
      if (budget->time > absl::ZeroDuration()) {
        limits_.metrics->PlanOvershoot(
            absl::ToDoubleSeconds(absl::Now() - (arrived + budget->time)));
      }
    }
    FillPlan(*s.model, *result, response);
    *response->mutable_search_time() =
        TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(on_core));
    response->set_final(true);
    s.last_used = absl::Now();
    return grpc::Status::OK;
  });
}

grpc::Status PlannerService::PlanStream(grpc::ServerContext* context,
                                        const v1::PlanStreamRequest* request,
                                        grpc::ServerWriter<v1::PlanResponse>* writer) {
  return Serve(*context, "PlanStream", request->plan().session_id(), [&]() -> grpc::Status {
    absl::StatusOr<Budget> total = ToBudget(request->plan(), limits_);
    if (!total.ok()) return ToGrpc(total.status());
    absl::Duration interval = absl::Milliseconds(100);
    if (request->has_report_interval()) {
      const auto& d = request->report_interval();
      interval = absl::Seconds(d.seconds()) + absl::Nanoseconds(d.nanos());
      if (interval < absl::Milliseconds(1)) {
        return Invalid("report_interval must be at least 1ms");
      }
    }
    std::shared_ptr<Session> session;
    if (grpc::Status held = LockForCall(*context, request->plan().session_id(), &session);
        !held.ok()) {
      return held;
    }
    Session& s = *session;
    MutexLock lock(&s.mu, std::adopt_lock);
    // The search runs in slices of one interval each; the tree persists, so the
    // slices are one search. Statistics accumulate across slices.
    const absl::Time start = absl::Now();
    const absl::Time end = total->time > absl::ZeroDuration() ? start + total->time
                                                              : absl::InfiniteFuture();
    const absl::Time deadline = Deadline(*context, limits_.deadline_margin);
    CpuSlots::Hold core(search_slots_.get(), std::min(end, deadline), /*urgent=*/false,
                        s.planner->options().search_threads);
    int64_t simulations = 0;
    absl::Duration on_core;
    PlanResult last;
    bool done = false;
    while (!done) {
      // Between messages the stream holds no core (below).
      if (!core.held()) core.Requeue();
      Budget slice;
      slice.time = std::min(interval, end - absl::Now());
      if (slice.time <= absl::ZeroDuration()) slice.time = absl::Nanoseconds(1);
      if (total->simulations > 0) slice.simulations = total->simulations - simulations;
      slice.deadline = deadline;
      absl::StatusOr<PlanResult> r = Search(s, slice, context, &core, &on_core);
      s.nodes.store(s.planner->node_count(), std::memory_order_relaxed);
      if (!r.ok()) return ToGrpc(r.status());
      simulations += r->simulations;
      if (limits_.metrics != nullptr) limits_.metrics->Simulations(r->simulations);
      last = *r;
      done = r->stopped_early || absl::Now() >= end ||
             (total->simulations > 0 && simulations >= total->simulations);
      if (done) last.stopped_early |= Starved(total->time, on_core);
      v1::PlanResponse message;
      FillPlan(*s.model, last, &message);
      message.set_simulations(simulations);
      *message.mutable_elapsed() =
          TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(absl::Now() - start));
      *message.mutable_search_time() =
          TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(on_core));
      message.set_final(done);
      // A Write blocks while the client does not read (its window is full):
      // without a core, and only for so long.
      core.Release();
      CallAlarms::Armed stalled(&call_alarms_, absl::Now() + limits_.stalled_stream_timeout,
                                context);
      if (!writer->Write(message)) {
        if (stalled.fired()) {
          std::fprintf(stderr,
                       "PlanStream: session %s: the client read nothing for %s; the stream "
                       "was cancelled (--stalled_stream_timeout)\n",
                       Quote(s.id).c_str(),
                       absl::FormatDuration(limits_.stalled_stream_timeout).c_str());
        }
        break;  // the client went away, or was sent away
      }
    }
    s.last_used = absl::Now();
    if (context->IsCancelled()) return grpc::Status::CANCELLED;
    return grpc::Status::OK;
  });
}

grpc::Status PlannerService::Advance(grpc::ServerContext* context, const v1::AdvanceRequest* request,
                                     v1::AdvanceResponse* response) {
  return Serve(*context, "Advance", request->session_id(), [&]() -> grpc::Status {
    absl::StatusOr<std::shared_ptr<Session>> session = FindForCaller(*context, request->session_id());
    if (!session.ok()) return ToGrpc(session.status());
    Session& s = **session;
    if (request->action_case() == v1::AdvanceRequest::ACTION_NOT_SET) {
      return Invalid("give the action as action_index or action_name");
    }
    if (request->observation_case() == v1::AdvanceRequest::OBSERVATION_NOT_SET) {
      return Invalid("give the observation as observation_index or observation_name");
    }
    absl::StatusOr<int> action =
        Resolve(*s.model, true, request->action_case() == v1::AdvanceRequest::kActionName,
                request->action_name(), request->action_index());
    if (!action.ok()) return ToGrpc(action.status());
    absl::StatusOr<int> observation = Resolve(
        *s.model, false, request->observation_case() == v1::AdvanceRequest::kObservationName,
        request->observation_name(), request->observation_index());
    if (!observation.ok()) return ToGrpc(observation.status());
    if (!WaitForSession(*context, s)) return GaveUpWaiting(*context);
    MutexLock lock(&s.mu, std::adopt_lock);
    if (absl::Status late = Late(*context); !late.ok()) return ToGrpc(late);
    // Advance moves the kept subtree and tops the root up, milliseconds on a
    // big tree: under admission control it is CPU work like a search, and
    // takes a slot rather than running beside two searches on two cores. It
    // goes ahead of the waiting searches (urgent): an agent waits on it, and
    // behind 32 searches' turns it took 17 ms at p50 (docs/decisions/0004-deadline-experiments.md).
    CpuSlots::Hold core(search_slots_.get(), Deadline(*context, limits_.deadline_margin),
                        /*urgent=*/true, s.planner->options().search_threads);
    absl::StatusOr<DurableSessions::Applied> applied = sessions_.Advance(
        s, *action, *observation,
        request->has_step() ? std::optional<int>(request->step()) : std::nullopt);
    s.nodes.store(s.planner->node_count(), std::memory_order_relaxed);
    if (!applied.ok()) return ToGrpc(applied.status());
    // A retry of the step last applied answers from the same root, which no
    // Plan changes: the same answer as the first time.
    FillBelief(*s.planner, 10, response->mutable_belief());
    response->set_steps(s.steps);
    response->set_terminal(s.planner->terminal());
    return grpc::Status::OK;
  });
}

grpc::Status PlannerService::GetBelief(grpc::ServerContext* context, const v1::GetBeliefRequest* request,
                                       v1::Belief* response) {
  return Serve(*context, "GetBelief", request->session_id(), [&]() -> grpc::Status {
    if (request->top_k() < 0 || request->top_k() > 1000) {
      return Invalid(absl::StrCat("top_k must be in [0, 1000], got ", request->top_k()));
    }
    std::shared_ptr<Session> session;
    if (grpc::Status held = LockForCall(*context, request->session_id(), &session); !held.ok()) {
      return held;
    }
    Session& s = *session;
    MutexLock lock(&s.mu, std::adopt_lock);
    FillBelief(*s.planner, request->top_k() == 0 ? 10 : request->top_k(), response);
    return grpc::Status::OK;
  });
}

grpc::Status PlannerService::GetTree(grpc::ServerContext* context,
                                     const v1::GetTreeRequest* request, v1::Tree* response) {
  return Serve(*context, "GetTree", request->session_id(), [&]() -> grpc::Status {
    TreeQuery query;
    if (request->has_max_depth()) query.max_depth = request->max_depth();
    if (request->has_max_nodes()) query.max_nodes = request->max_nodes();
    query.min_visits = request->min_visits();
    if (query.max_depth < 1 || query.max_depth > 100) {
      return Invalid(absl::StrCat("max_depth must be in [1, 100], got ", query.max_depth));
    }
    if (query.max_nodes < 1 || query.max_nodes > 10000) {
      return Invalid(absl::StrCat("max_nodes must be in [1, 10000] (the limit), got ",
                                  query.max_nodes));
    }
    if (query.min_visits < 0) {
      return Invalid(absl::StrCat("min_visits must be >= 0, got ", query.min_visits));
    }
    std::shared_ptr<Session> session;
    if (grpc::Status held = LockForCall(*context, request->session_id(), &session); !held.ok()) {
      return held;
    }
    Session& s = *session;
    MutexLock lock(&s.mu, std::adopt_lock);
    AppendTreeMessage(s.planner->Tree(query), *s.model, response);
    return grpc::Status::OK;
  });
}

grpc::Status PlannerService::DeleteSession(grpc::ServerContext* context,
                                           const v1::DeleteSessionRequest* request,
                                           v1::DeleteSessionResponse*) {
  return Serve(*context, "DeleteSession", request->session_id(), [&]() -> grpc::Status {
    absl::StatusOr<std::shared_ptr<Session>> session =
        FindForCaller(*context, request->session_id());
    if (!session.ok()) return ToGrpc(session.status());
    return ToGrpc(sessions_.Delete(request->session_id()));
  });
}

grpc::Status PlannerService::ListSessions(grpc::ServerContext* context, const v1::ListSessionsRequest*,
                                          v1::ListSessionsResponse* response) {
  return Serve(*context, "ListSessions", "", [&]() -> grpc::Status {
    // Listing may load sessions from the store; their idle time starts then.
    const std::vector<std::shared_ptr<Session>> listed = sessions_.List(SessionTokens(*context));
    const absl::Time now = absl::Now();
    for (const std::shared_ptr<Session>& s : listed) {
      v1::SessionSummary* out = response->add_sessions();
      out->set_session_id(s->id);
      out->set_domain(s->domain);
      out->set_params(s->params);
      // A session busy planning is listed without waiting for it.
      if (!s->mu.TryLock()) continue;
      out->set_algorithm(s->planner->options().algorithm == Algorithm::kPomcp ? v1::POMCP
                                                                             : v1::POMCPE);
      out->set_steps(s->steps);
      out->set_terminal(s->planner->terminal());
      out->set_nodes(s->planner->node_count());
      *out->mutable_idle() =
          TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(now - s->last_used));
      s->mu.Unlock();
    }
    return grpc::Status::OK;
  });
}

}  // namespace pomcpe
