// Copyright 2026 The pomcpe Authors.
//
// Sessions that outlive the process: the sessions a replica holds in memory
// (SessionManager), written through to a session store shared by every
// replica that opens it (store/session_store.h).
//
//  - CreateSession and Advance return only once the store holds the new
//    state; Plan writes nothing (the tree is not stored).
//  - A replica asked for a session it does not hold loads it from the store
//    (lazy restore) once the caller's token matches the stored hash: the
//    model is rebuilt from the stored request, the root takes the stored
//    particles, the planner the stored generator; the tree starts empty.
//  - Before it answers, a replica compares its copy's version with the
//    store's, and reloads when another replica has advanced the session.
//  - An Advance is a compare-and-swap on that version: of two replicas that
//    apply step k at once, one wins; the other reloads and answers from what
//    the winner stored.
//  - Whatever the store refuses leaves memory as it was: a step is applied
//    in memory only after the store has it.
//  - Memory holds at most --max_sessions sessions; with a store, the least
//    recently used one that no call holds leaves memory (not the store) to
//    make room for another, and is loaded again on its next call.
//
// Without a store (--session_store=memory) the same calls keep sessions in
// memory only.

#ifndef POMCPE_SERVER_DURABLE_SESSIONS_H_
#define POMCPE_SERVER_DURABLE_SESSIONS_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pomcpe/v1/planner_service.pb.h"
#include "server/session_manager.h"
#include "store/session_store.h"

namespace pomcpe {

class DurableSessions {
 public:
  // What a CreateSession request makes: the service's rules (limits,
  // defaults) live in the builder, so that a restore follows them too.
  struct Built {
    std::shared_ptr<const Model> model;
    std::unique_ptr<Planner> planner;
    // A model file's SHA-256 when the model came from --models_dir, else
    // empty: a restore refuses a file that changed under the session.
    std::string model_file_sha256;
  };
  // Asked while a model loads; a non-OK status ends the load with it (the
  // caller left, its deadline passed). May be empty.
  using Interrupted = std::function<absl::Status()>;
  using Builder = std::function<absl::StatusOr<Built>(const pomcpe::v1::CreateSessionRequest&,
                                                      const Interrupted&)>;

  // `store` may be null (memory only).
  DurableSessions(SessionLimits limits, std::shared_ptr<SessionStore> store, Builder build);

  SessionManager& memory() { return memory_; }
  SessionStore* store() const { return store_.get(); }

  struct Created {
    std::shared_ptr<Session> session;
    std::string token;  // given to the caller once, never kept
  };
  // Builds, stores and holds a new session. RESOURCE_EXHAUSTED at
  // --max_sessions (before anything is built), the builder's errors, the
  // store's.
  absl::StatusOr<Created> Create(const pomcpe::v1::CreateSessionRequest& request,
                                 const Interrupted& interrupted = nullptr);

  // The session `id` if `tokens` hold its token, from memory or restored
  // from the store: NOT_FOUND, UNAUTHENTICATED, PERMISSION_DENIED, or
  // DATA_LOSS / FAILED_PRECONDITION when a stored session cannot be restored
  // (a corrupt record, a model file that changed).
  absl::StatusOr<std::shared_ptr<Session>> Find(const std::string& id,
                                                const std::vector<std::string>& tokens,
                                                const Interrupted& interrupted = nullptr);

  // Brings the copy up to the store's version (another replica may have
  // advanced it) and notes the use. NOT_FOUND when the session was deleted
  // elsewhere (it leaves memory too).
  absl::Status Sync(Session& session) ABSL_EXCLUSIVE_LOCKS_REQUIRED(session.mu);

  // Applies the real step (action, observation), durable first, on a copy
  // that need not be Synced first (the store's compare-and-swap finds a
  // stale one). With
  // `step`, the step the caller believes the session is at: a repeat of the
  // last step applied with the same action and observation returns
  // kAlreadyApplied and changes nothing; another step is
  // FAILED_PRECONDITION naming both. The planner's errors (an impossible
  // observation, an ended episode, a model that threw) change nothing.
  // `belief` (may be null) receives the summary of the root the step leads
  // to, its `top_k` states named before anything changes: what the model
  // throws while it names them goes through to the caller, the step not
  // taken.
  enum class Applied { kNow, kAlready };
  absl::StatusOr<Applied> Advance(Session& session, int action, const Observation& observation,
                                  std::optional<int> step, BeliefSummary* belief = nullptr,
                                  int top_k = 10) ABSL_EXCLUSIVE_LOCKS_REQUIRED(session.mu);

  // Deletes the session from the store, then from memory.
  absl::Status Delete(const std::string& id);

  // The sessions whose tokens `tokens` hold: those in memory, and those the
  // store holds that no call has loaded here yet (restored for the listing).
  std::vector<std::shared_ptr<Session>> List(const std::vector<std::string>& tokens);

 private:
  absl::Status Reload(Session& session) ABSL_EXCLUSIVE_LOCKS_REQUIRED(session.mu);
  // Reload when the store's version differs; NOT_FOUND (and out of memory)
  // when the session is gone from the store.
  absl::Status Refresh(Session& session) ABSL_EXCLUSIVE_LOCKS_REQUIRED(session.mu);
  absl::StatusOr<std::shared_ptr<Session>> Restore(const std::string& id,
                                                   const std::vector<std::string>& tokens,
                                                   const Interrupted& interrupted);
  static std::string SealedState(int steps, const History& history,
                                 const RootCheckpoint& checkpoint, bool terminal);
  // The store's idle sweep, at most once a minute (the manager's thread).
  void Sweep();

  const std::shared_ptr<SessionStore> store_;
  const Builder build_;
  const absl::Duration idle_timeout_;
  absl::Time next_sweep_;  // only the manager's thread touches it
  SessionManager memory_;  // last: its thread calls Sweep
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_DURABLE_SESSIONS_H_
