// Copyright 2026 The pomcpe Authors.
//
// The pomcpe.v1.Planner gRPC service (proto/pomcpe/v1/planner_service.proto):
// turns requests into calls on domains/ and planner/, and absl::Status into
// gRPC status codes. Validation happens before anything is changed, so a bad
// request leaves a session exactly as it was.
//
// Its parts, each a file of its own: the messages' conversion
// (server/convert.h), the call's time (server/call_deadline.h), the search
// in turns of a core (server/search_turns.h), the operator's log
// (server/rpc_log.h); the handlers in service.cc put them together.

#ifndef POMCPE_SERVER_SERVICE_H_
#define POMCPE_SERVER_SERVICE_H_

#include <atomic>
#include <memory>

#include "absl/functional/function_ref.h"
#include "absl/time/time.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "server/model_source.h"
#include "server/shared_models.h"
#include "server/call_alarms.h"
#include "server/convert.h"
#include "server/cpu_slots.h"
#include "server/search_workers.h"
#include "server/durable_sessions.h"
#include "server/metrics.h"
#include "server/search_turns.h"
#include "server/session_manager.h"
#include "store/session_store.h"

namespace pomcpe {

struct ServiceLimits {
  SessionLimits sessions;
  // Where sessions outlive the process (server/durable_sessions.h); null:
  // in memory only.
  std::shared_ptr<SessionStore> store;
  int64_t max_nodes_per_session = 2'000'000;  // 0: unlimited
  absl::Duration max_budget = absl::Seconds(60);
  int64_t max_simulations = 100'000'000;  // per Plan call
  int max_particles = 1'000'000;
  ModelSourceOptions models;
  // Non-empty: every Planner call must carry "authorization: Bearer <this>".
  std::string auth_token;
  // One log line per RPC on stderr when > 0.
  int verbosity = 0;
  // Searches that run at once (server/cpu_slots.h): 0 = one per core,
  // -1 = no admission control (every Plan searches in its own thread).
  int search_slots = 0;
  // How long a search keeps its slot while others wait (cpu_slots.h): long
  // enough that the hand-offs of a turn cost little search, short enough
  // that no answer waits long (docs/decisions/0004-deadline-experiments.md).
  absl::Duration search_slice = absl::Milliseconds(2);
  // true: searches run at background priority on their own threads
  // (server/search_workers.h), so RPC handling preempts them. Off by
  // default: at background priority a search gets no CPU while any other
  // process on the host (or in its cgroup) is busy, and then misses its
  // deadline; for a server whose cores are its own (a dedicated host, or a
  // container, which has its cgroup). false: on the RPC's thread.
  bool background_searches = false;
  // Most threads one session's Plan may search with (planner.search_threads);
  // 0: one per core.
  int max_search_threads = 0;
  // How long before the caller's gRPC deadline a search stops, so that the
  // answer is written and on its way in time: this much, or a fifth of the
  // time left if that is less (a 20 ms deadline keeps 16 ms of search). It
  // absorbs the write and the scheduling delays of a loaded machine; a call
  // with a time budget shorter than its deadline never pays it.
  absl::Duration deadline_margin = absl::Milliseconds(20);
  // Longest a model may take to load (parse and compile) for one call,
  // whatever its deadline: past it the call is RESOURCE_EXHAUSTED.
  absl::Duration max_model_load_time = absl::Seconds(10);
  // A PlanStream message the client has not taken after this long (its
  // HTTP/2 window stayed full) cancels the stream: it holds no core while
  // it waits, but its thread and its session.
  absl::Duration stalled_stream_timeout = absl::Seconds(2);
  // Non-null: every call and search is counted there (server/metrics.h).
  std::shared_ptr<ServerMetrics> metrics;
};

class PlannerService final : public pomcpe::v1::Planner::Service {
 public:
  explicit PlannerService(ServiceLimits limits);
  // Destroy only after the server's Shutdown() and Wait(): then no handler
  // runs. It waits for the last one's bookkeeping to be visible, so that
  // what handlers wrote happens before the members are destroyed, through
  // an edge ThreadSanitizer sees (gRPC's own, inside uninstrumented
  // libgrpc, it does not).
  ~PlannerService() override;

  grpc::Status ListDomains(grpc::ServerContext* context,
                           const pomcpe::v1::ListDomainsRequest* request,
                           pomcpe::v1::ListDomainsResponse* response) override;
  grpc::Status DescribeDomain(grpc::ServerContext* context,
                              const pomcpe::v1::DescribeDomainRequest* request,
                              pomcpe::v1::DomainDescription* response) override;
  grpc::Status CreateSession(grpc::ServerContext* context,
                             const pomcpe::v1::CreateSessionRequest* request,
                             pomcpe::v1::Session* response) override;
  grpc::Status Plan(grpc::ServerContext* context, const pomcpe::v1::PlanRequest* request,
                    pomcpe::v1::PlanResponse* response) override;
  grpc::Status PlanStream(grpc::ServerContext* context,
                          const pomcpe::v1::PlanStreamRequest* request,
                          grpc::ServerWriter<pomcpe::v1::PlanResponse>* writer) override;
  grpc::Status Advance(grpc::ServerContext* context, const pomcpe::v1::AdvanceRequest* request,
                       pomcpe::v1::AdvanceResponse* response) override;
  grpc::Status GetBelief(grpc::ServerContext* context,
                         const pomcpe::v1::GetBeliefRequest* request,
                         pomcpe::v1::Belief* response) override;
  grpc::Status GetTree(grpc::ServerContext* context, const pomcpe::v1::GetTreeRequest* request,
                       pomcpe::v1::Tree* response) override;
  grpc::Status DeleteSession(grpc::ServerContext* context,
                             const pomcpe::v1::DeleteSessionRequest* request,
                             pomcpe::v1::DeleteSessionResponse* response) override;
  grpc::Status ListSessions(grpc::ServerContext* context,
                            const pomcpe::v1::ListSessionsRequest* request,
                            pomcpe::v1::ListSessionsResponse* response) override;

  SessionManager& sessions() { return sessions_.memory(); }

 private:
  // What a handler tells Serve about its call as it goes.
  struct Call {
    std::string domain;  // the domain whose model the call uses, once known
  };
  // What every call shares: the server-wide token (--auth_token_file)
  // checked before the handler runs, the call's metrics, the operator's log
  // line (server/rpc_log.h), and the status as gRPC's. What a model throws
  // and the handler did not catch (a name for the answer, a description)
  // becomes INTERNAL here (port/model_fault.h); every model fault is named
  // with the call's domain.
  grpc::Status Serve(const grpc::ServerContext& context, const char* method,
                     const std::string& session, absl::FunctionRef<absl::Status(Call&)> handler);

  // The session `id` when the call carries its token: NOT_FOUND,
  // UNAUTHENTICATED (no token) or PERMISSION_DENIED (wrong token) otherwise.
  // A session restored from the store loads its model as CreateSession does
  // (see LoadGuard in service.cc). Sets call.domain.
  absl::StatusOr<std::shared_ptr<Session>> FindForCaller(Call& call,
                                                         const grpc::ServerContext& context,
                                                         const std::string& id);
  // With the session's lock just taken: DEADLINE_EXCEEDED when the caller's
  // deadline passed while it waited for it, else the session brought up to
  // the store's version (DurableSessions::Sync).
  absl::Status Ready(const grpc::ServerContext& context, Session& s)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(s.mu);
  // What Plan, PlanStream, GetBelief and GetTree do with the caller's
  // session (FindForCaller) before they touch it: take its lock, waiting at
  // most until the call's deadline or its cancellation (a call that would
  // get it too late to answer neither waits on nor does anything), and
  // bring it up to the store's version (Ready). True with the lock held, for
  // the caller to adopt (MutexLock(&s.mu, std::adopt_lock)); false, with
  // *why set, without it.
  bool TakeForCall(const grpc::ServerContext& context, Session& s, absl::Status* why)
      ABSL_EXCLUSIVE_TRYLOCK_FUNCTION(true, s.mu);
  // A CreateSession request's model and planner, under this server's
  // limits: for new sessions and for restored ones alike.
  // The load is asked `interrupted` as it goes.
  absl::StatusOr<DurableSessions::Built> Build(const pomcpe::v1::CreateSessionRequest& request,
                                               const DurableSessions::Interrupted& interrupted);

  // The search of Plan and PlanStream on the session's planner (its lock
  // held), in turns of the cores `core` holds (SearchInTurns), stopped when
  // the caller leaves or the session is deleted (then NOT_FOUND).
  absl::StatusOr<SearchTurnsResult> Search(Session& session, const Budget& budget,
                                           grpc::ServerContext* context, CpuSlots::Hold& core)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(session.mu);
  BudgetLimits budget_limits() const { return {limits_.max_budget, limits_.max_simulations}; }

  const ServiceLimits limits_;
  const std::shared_ptr<CallMetrics> metrics_;  // limits_.metrics, or a NullMetrics
  SharedModels models_;
  DurableSessions sessions_;
  std::unique_ptr<CpuSlots> search_slots_;  // null: no admission control
  std::unique_ptr<SearchWorkers> search_workers_;  // null: searches on RPC threads
  CallAlarms call_alarms_;  // ends PlanStreams whose clients stopped reading
  std::atomic<int> calls_in_flight_{0};  // handlers inside Serve
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_SERVICE_H_
