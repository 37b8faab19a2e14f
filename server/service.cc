// Copyright 2026 The pomcpe Authors.
//
// The handlers: each reads its request (server/convert.h), takes the
// caller's session, calls the planner or the sessions, and writes its
// response. What every call shares is in Serve; the time rules are in
// server/call_deadline.h, the search's turns in server/search_turns.h.

#include "server/service.h"

#include <algorithm>
#include <optional>
#include <string>
#include <thread>

#include "absl/cleanup/cleanup.h"
#include "absl/strings/str_cat.h"
#include "port/model_fault.h"
#include "port/quote.h"
#include "port/status_reason.h"
#include "server/access.h"
#include "server/call_deadline.h"
#include "server/convert.h"
#include "server/planner_config.h"
#include "server/rpc_log.h"
#include "server/search_turns.h"
#include "view/tree_message.h"

namespace pomcpe {
namespace {

// The status as the client receives it: its message bounded (a message
// built from a client's text must not outgrow what the client accepts).
grpc::Status ToGrpc(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), BoundForClient(s.message()));
}

// Takes the session's lock for a call. While another call holds it, waits
// at most until the call's deadline or its cancellation: a call that would
// get the session too late to answer neither waits on (keeping its thread)
// nor does anything once it gets it.
bool WaitForSession(const grpc::ServerContext& context, Session& s)
    ABSL_EXCLUSIVE_TRYLOCK_FUNCTION(true, s.mu) {
  return s.mu.LockUntil(CallEnd(context), [&] { return context.IsCancelled(); });
}

// Why WaitForSession gave up.
absl::Status GaveUpWaiting(const grpc::ServerContext& context) {
  absl::Status late = Late(context);
  if (late.ok()) late = absl::DeadlineExceededError("the call's deadline passed");
  return late;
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
      core_.emplace(slots_, std::min(end, CallEnd(context_)));
    } else {
      core_->Yield();
    }
    if (absl::Status late = Late(context_, "while its model loaded", "nothing was created");
        !late.ok()) {
      return late;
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

}  // namespace

PlannerService::PlannerService(ServiceLimits limits)
    : limits_(limits),
      metrics_(limits.metrics != nullptr ? std::shared_ptr<CallMetrics>(limits.metrics)
                                         : std::make_shared<NullMetrics>()),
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
  metrics_->SetHeld([this] {
    CallMetrics::Held held;
    for (const std::shared_ptr<Session>& s : sessions_.memory().List()) {
      ++held.sessions;
      held.tree_nodes += s->nodes.load(std::memory_order_relaxed);
    }
    held.models = models_.live();
    return held;
  });
}

PlannerService::~PlannerService() {
  while (calls_in_flight_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
}

grpc::Status PlannerService::Serve(const grpc::ServerContext& context, const char* method,
                                   const std::string& session,
                                   absl::FunctionRef<absl::Status(Call&)> handler) {
  calls_in_flight_.fetch_add(1, std::memory_order_relaxed);
  const absl::Cleanup done = [this] { calls_in_flight_.fetch_sub(1, std::memory_order_release); };
  const absl::Time began = absl::Now();
  const SessionStore* store = sessions_.store();
  RpcLog log(limits_.verbosity, method, session, store != nullptr ? store->name() : "");
  Call call;
  absl::Status status = CheckServerToken(context, limits_.auth_token);
  if (status.ok()) {
    // gRPC would answer a handler's exception with UNKNOWN and no message.
    // What reaches here changed no session's step, belief or history: the
    // planner catches what it calls itself, and the handlers ask the model
    // for names before they change anything.
    status = GuardModelCall("the model, asked for this call's answer,",
                            [&] { return handler(call); });
    status = NameDomain(status, call.domain);
  }
  metrics_->Rpc(method, static_cast<grpc::StatusCode>(status.code()),
                absl::ToDoubleSeconds(absl::Now() - began));
  return ToGrpc(log.Done(status));
}

absl::Status PlannerService::Ready(const grpc::ServerContext& context, Session& s) {
  if (absl::Status late = Late(context); !late.ok()) return late;
  return sessions_.Sync(s);
}

bool PlannerService::TakeForCall(const grpc::ServerContext& context, Session& s,
                                 absl::Status* why) {
  if (!WaitForSession(context, s)) {
    *why = GaveUpWaiting(context);
    return false;
  }
  if (absl::Status ready = Ready(context, s); !ready.ok()) {
    s.mu.Unlock();
    *why = ready;
    return false;
  }
  return true;
}

absl::StatusOr<SearchTurnsResult> PlannerService::Search(Session& session, const Budget& budget,
                                                         grpc::ServerContext* context,
                                                         CpuSlots::Hold& core) {
  absl::StatusOr<SearchTurnsResult> searched =
      SearchInTurns(*session.planner, budget, core, search_workers_.get(), [&] {
        // A deleted session's search is nobody's: it stops and frees the core.
        return context->IsCancelled() || session.deleted.load(std::memory_order_relaxed);
      });
  session.nodes.store(session.planner->node_count(), std::memory_order_relaxed);
  if (!searched.ok()) return searched.status();
  if (session.deleted.load(std::memory_order_relaxed)) {
    return absl::NotFoundError(
        absl::StrCat("session ", Quote(session.id), " was deleted while this call searched"));
  }
  if (context->IsCancelled()) searched->plan.stopped_early = true;
  metrics_->Simulations(searched->plan.simulations);
  return searched;
}

grpc::Status PlannerService::ListDomains(grpc::ServerContext* context, const v1::ListDomainsRequest*,
                                         v1::ListDomainsResponse* response) {
  return Serve(*context, "ListDomains", "", [&](Call&) {
    pomcpe::ListDomains(response);
    return absl::OkStatus();
  });
}

grpc::Status PlannerService::DescribeDomain(grpc::ServerContext* context,
                                            const v1::DescribeDomainRequest* request,
                                            v1::DomainDescription* response) {
  return Serve(*context, "DescribeDomain", "", [&](Call& call) -> absl::Status {
    call.domain = request->domain();
    LoadGuard guard(*context, search_slots_.get(), limits_.max_model_load_time);
    absl::StatusOr<std::shared_ptr<const Model>> model = models_.Load(
        request->domain(), request->params(), request->model_text(), guard.Function());
    if (!model.ok()) return model.status();
    Describe(**model, request->domain(), request->params(), response);
    return absl::OkStatus();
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
    return AtServerLimit(absl::InvalidArgumentError(absl::StrCat(
        "planner.search_threads must be in [1, ", max_threads,
        "] on this server (--max_search_threads), got ", options->search_threads)));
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
  return Serve(*context, "CreateSession", "", [&](Call& call) -> absl::Status {
    call.domain = request->domain();
    LoadGuard guard(*context, search_slots_.get(), limits_.max_model_load_time);
    // The description first, while nothing exists: a model that throws
    // there leaves no session behind. The model stays loaded for the
    // session's Build, which finds it (SharedModels).
    absl::StatusOr<std::shared_ptr<const Model>> model = models_.Load(
        request->domain(), request->params(), request->model_text(), guard.Function());
    if (!model.ok()) return model.status();
    Describe(**model, request->domain(), request->params(), response->mutable_domain());
    absl::StatusOr<DurableSessions::Created> created =
        sessions_.Create(*request, guard.Function());
    if (!created.ok()) return created.status();
    Session& s = *created->session;
    MutexLock lock(&s.mu);
    response->set_session_id(s.id);
    response->set_session_token(created->token);
    *response->mutable_planner() =
        ConfigFromOptions(s.planner->options(), request->planner().variant());
    response->set_steps(0);
    response->set_terminal(s.planner->terminal());
    response->set_nodes(s.planner->node_count());
    s.nodes.store(s.planner->node_count(), std::memory_order_relaxed);
    return absl::OkStatus();
  });
}

absl::StatusOr<std::shared_ptr<Session>> PlannerService::FindForCaller(
    Call& call, const grpc::ServerContext& context, const std::string& id) {
  LoadGuard guard(context, search_slots_.get(), limits_.max_model_load_time);
  absl::StatusOr<std::shared_ptr<Session>> found =
      sessions_.Find(id, SessionTokens(context), guard.Function());
  if (found.ok()) call.domain = (*found)->domain;
  return found;
}

grpc::Status PlannerService::Plan(grpc::ServerContext* context, const v1::PlanRequest* request,
                                  v1::PlanResponse* response) {
  // The budget counts from here: time spent waiting for the session or for
  // a core is the caller's time too.
  const absl::Time arrived = absl::Now();
  return Serve(*context, "Plan", request->session_id(), [&](Call& call) -> absl::Status {
    absl::StatusOr<Budget> budget = BudgetOf(*request, budget_limits());
    if (!budget.ok()) return budget.status();
    absl::StatusOr<std::shared_ptr<Session>> session = FindForCaller(call, *context, request->session_id());
    if (!session.ok()) return session.status();
    Session& s = **session;
    absl::Status why;
    if (!TakeForCall(*context, s, &why)) return why;
    MutexLock lock(&s.mu, std::adopt_lock);
    budget->deadline = SearchDeadline(*context, limits_.deadline_margin);
    budget->started = arrived;
    const absl::Time end =
        std::min(budget->deadline, budget->time > absl::ZeroDuration() ? arrived + budget->time
                                                                       : absl::InfiniteFuture());
    const absl::Time asked = absl::Now();
    CpuSlots::Hold core(search_slots_.get(), end, /*urgent=*/false,
                        s.planner->options().search_threads);
    metrics_->SearchSlotWait(absl::ToDoubleSeconds(absl::Now() - asked));
    absl::StatusOr<SearchTurnsResult> searched = Search(s, *budget, context, core);
    if (!searched.ok()) return searched.status();
    PlanResult& result = searched->plan;
    result.stopped_early |= Starved(*budget, result.simulations, searched->on_core);
    if (budget->time > absl::ZeroDuration()) {
      metrics_->PlanOvershoot(absl::ToDoubleSeconds(absl::Now() - (arrived + budget->time)));
    }
    FillPlan(*s.model, result, response);
    *response->mutable_search_time() = ProtoDuration(searched->on_core);
    response->set_final(true);
    s.last_used = absl::Now();
    return absl::OkStatus();
  });
}

grpc::Status PlannerService::PlanStream(grpc::ServerContext* context,
                                        const v1::PlanStreamRequest* request,
                                        grpc::ServerWriter<v1::PlanResponse>* writer) {
  return Serve(*context, "PlanStream", request->plan().session_id(), [&](Call& call) -> absl::Status {
    absl::StatusOr<Budget> total = BudgetOf(request->plan(), budget_limits());
    if (!total.ok()) return total.status();
    absl::StatusOr<absl::Duration> interval = ReportIntervalOf(*request);
    if (!interval.ok()) return interval.status();
    absl::StatusOr<std::shared_ptr<Session>> session = FindForCaller(call, *context, request->plan().session_id());
    if (!session.ok()) return session.status();
    Session& s = **session;
    absl::Status why;
    if (!TakeForCall(*context, s, &why)) return why;
    MutexLock lock(&s.mu, std::adopt_lock);
    // The search runs in slices of one interval each; the tree persists, so the
    // slices are one search. Statistics accumulate across slices.
    const absl::Time start = absl::Now();
    const absl::Time end = total->time > absl::ZeroDuration() ? start + total->time
                                                              : absl::InfiniteFuture();
    const absl::Time deadline = SearchDeadline(*context, limits_.deadline_margin);
    CpuSlots::Hold core(search_slots_.get(), std::min(end, deadline), /*urgent=*/false,
                        s.planner->options().search_threads);
    int64_t simulations = 0;
    absl::Duration on_core;
    bool done = false;
    while (!done) {
      // Between messages the stream holds no core (below).
      if (!core.held()) core.Requeue();
      Budget slice;
      slice.time = std::min(*interval, end - absl::Now());
      if (slice.time <= absl::ZeroDuration()) slice.time = absl::Nanoseconds(1);
      if (total->simulations > 0) slice.simulations = total->simulations - simulations;
      slice.deadline = deadline;
      absl::StatusOr<SearchTurnsResult> searched = Search(s, slice, context, core);
      if (!searched.ok()) return searched.status();
      PlanResult& last = searched->plan;
      simulations += last.simulations;
      on_core += searched->on_core;
      done = last.stopped_early || absl::Now() >= end ||
             (total->simulations > 0 && simulations >= total->simulations);
      if (done) last.stopped_early |= Starved(*total, simulations, on_core);
      v1::PlanResponse message;
      FillPlan(*s.model, last, &message);
      message.set_simulations(simulations);
      *message.mutable_elapsed() = ProtoDuration(absl::Now() - start);
      *message.mutable_search_time() = ProtoDuration(on_core);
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
    if (context->IsCancelled()) return absl::CancelledError("");
    return absl::OkStatus();
  });
}

grpc::Status PlannerService::Advance(grpc::ServerContext* context, const v1::AdvanceRequest* request,
                                     v1::AdvanceResponse* response) {
  return Serve(*context, "Advance", request->session_id(), [&](Call& call) -> absl::Status {
    absl::StatusOr<std::shared_ptr<Session>> session = FindForCaller(call, *context, request->session_id());
    if (!session.ok()) return session.status();
    Session& s = **session;
    absl::StatusOr<int> action = ActionOf(*s.model, *request);
    if (!action.ok()) return action.status();
    absl::StatusOr<Observation> observation = ObservationOf(*s.model, *request);
    if (!observation.ok()) return observation.status();
    if (!WaitForSession(*context, s)) return GaveUpWaiting(*context);
    MutexLock lock(&s.mu, std::adopt_lock);
    if (absl::Status late = Late(*context); !late.ok()) return late;
    // Advance moves the kept subtree and tops the root up, milliseconds on a
    // big tree: under admission control it is CPU work like a search, and
    // takes a slot rather than running beside two searches on two cores. It
    // goes ahead of the waiting searches (urgent): an agent waits on it, and
    // behind every waiting search's turn it would wait a slice per search
    // (docs/decisions/0004-deadline-experiments.md measures it).
    CpuSlots::Hold core(search_slots_.get(), SearchDeadline(*context, limits_.deadline_margin),
                        /*urgent=*/true, s.planner->options().search_threads);
    BeliefSummary belief;
    absl::StatusOr<DurableSessions::Applied> applied = sessions_.Advance(
        s, *action, *observation,
        request->has_step() ? std::optional<int>(request->step()) : std::nullopt, &belief);
    s.nodes.store(s.planner->node_count(), std::memory_order_relaxed);
    if (!applied.ok()) return applied.status();
    // A retry of the step last applied answers from the same root, which no
    // Plan changes: the same answer as the first time.
    FillBelief(belief, response->mutable_belief());
    response->set_steps(s.steps);
    response->set_terminal(s.planner->terminal());
    return absl::OkStatus();
  });
}

grpc::Status PlannerService::GetBelief(grpc::ServerContext* context, const v1::GetBeliefRequest* request,
                                       v1::Belief* response) {
  return Serve(*context, "GetBelief", request->session_id(), [&](Call& call) -> absl::Status {
    if (request->top_k() < 0 || request->top_k() > 1000) {
      return absl::InvalidArgumentError(
          absl::StrCat("top_k must be in [0, 1000], got ", request->top_k()));
    }
    absl::StatusOr<std::shared_ptr<Session>> session = FindForCaller(call, *context, request->session_id());
    if (!session.ok()) return session.status();
    Session& s = **session;
    absl::Status why;
    if (!TakeForCall(*context, s, &why)) return why;
    MutexLock lock(&s.mu, std::adopt_lock);
    FillBelief(*s.planner, request->top_k() == 0 ? 10 : request->top_k(), response);
    return absl::OkStatus();
  });
}

grpc::Status PlannerService::GetTree(grpc::ServerContext* context,
                                     const v1::GetTreeRequest* request, v1::Tree* response) {
  return Serve(*context, "GetTree", request->session_id(), [&](Call& call) -> absl::Status {
    absl::StatusOr<TreeQuery> query = TreeQueryOf(*request);
    if (!query.ok()) return query.status();
    absl::StatusOr<std::shared_ptr<Session>> session = FindForCaller(call, *context, request->session_id());
    if (!session.ok()) return session.status();
    Session& s = **session;
    absl::Status why;
    if (!TakeForCall(*context, s, &why)) return why;
    MutexLock lock(&s.mu, std::adopt_lock);
    AppendTreeMessage(s.planner->Tree(*query), *s.model, response);
    return absl::OkStatus();
  });
}

grpc::Status PlannerService::DeleteSession(grpc::ServerContext* context,
                                           const v1::DeleteSessionRequest* request,
                                           v1::DeleteSessionResponse*) {
  return Serve(*context, "DeleteSession", request->session_id(), [&](Call& call) -> absl::Status {
    absl::StatusOr<std::shared_ptr<Session>> session =
        FindForCaller(call, *context, request->session_id());
    if (!session.ok()) return session.status();
    return sessions_.Delete(request->session_id());
  });
}

grpc::Status PlannerService::ListSessions(grpc::ServerContext* context, const v1::ListSessionsRequest*,
                                          v1::ListSessionsResponse* response) {
  return Serve(*context, "ListSessions", "", [&](Call&) {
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
      *out->mutable_idle() = ProtoDuration(now - s->last_used);
      s->mu.Unlock();
    }
    return absl::OkStatus();
  });
}

}  // namespace pomcpe
