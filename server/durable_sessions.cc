// Copyright 2026 The pomcpe Authors.

#include "server/durable_sessions.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/protobuf/util/time_util.h"
#include "port/model_fault.h"
#include "port/quote.h"
#include "port/status_reason.h"
#include "server/access.h"
#include "server/digest.h"
#include "server/session_record.h"

namespace pomcpe {
namespace {


// The store hears of a session's use (a Touch) at most this often, so
// that Plans, which write nothing else, keep it from expiring.
absl::Duration TouchInterval(absl::Duration idle_timeout) { return idle_timeout / 10; }

std::string What(const std::string& id, const char* part) {
  return absl::StrCat("session ", Quote(id), "s ", part, " in the server's session store");
}

// A stored session that cannot become a session again: the code stays (so
// an operator sees DATA_LOSS or FAILED_PRECONDITION), the message says which.
absl::Status CannotRestore(const std::string& id, const absl::Status& why) {
  return Rewrapped(why.code(), absl::StrCat("session ", Quote(id), " cannot be restored: "), why);
}

}  // namespace

DurableSessions::DurableSessions(SessionLimits limits, std::shared_ptr<SessionStore> store,
                                 Builder build)
    : store_(std::move(store)),
      build_(std::move(build)),
      idle_timeout_(limits.idle_timeout),
      next_sweep_(absl::Now()),
      memory_([&] {
        if (store_ != nullptr) limits.housekeeping = [this] { Sweep(); };
        return limits;
      }()) {}

void DurableSessions::Sweep() {
  const absl::Time now = absl::Now();
  if (idle_timeout_ <= absl::ZeroDuration() || now < next_sweep_) return;
  next_sweep_ = now + absl::Minutes(1);
  // A store that is down now is swept on a later round.
  (void)store_->DeleteIdle(now - idle_timeout_);
}

std::string DurableSessions::SealedState(int steps, const History& history,
                                         const RootCheckpoint& checkpoint, bool terminal) {
  return pomcpe::Seal(StateOf(steps, history, checkpoint, terminal));
}

absl::StatusOr<DurableSessions::Created> DurableSessions::Create(
    const v1::CreateSessionRequest& request, const Interrupted& interrupted) {
  // Without a store, refuse before building a planner (its particles cost
  // time); Add checks again. With a store, memory holds the sessions in use
  // and the store the rest: Add makes room by sending the least recently
  // used one back to the store.
  if (store_ == nullptr) {
    if (absl::Status full = memory_.CheckCapacity(); !full.ok()) return full;
  }
  absl::StatusOr<Built> built = build_(request, interrupted);
  if (!built.ok()) return built.status();
  Created created;
  created.token = NewSecret();
  auto session = std::make_shared<Session>(NewSecret(), Sha256(created.token), request.domain(),
                                           request.params(), built->model);
  const absl::Time now = absl::Now();
  MutexLock lock(&session->mu);
  session->planner = std::move(built->planner);
  session->last_used = session->store_touched = now;
  if (store_ != nullptr) {
    v1::SessionSpec spec;
    spec.set_format(1);
    spec.set_session_id(session->id);
    spec.set_token_sha256(session->token_sha256);
    *spec.mutable_request() = request;
    spec.set_model_file_sha256(built->model_file_sha256);
    *spec.mutable_created() = google::protobuf::util::TimeUtil::NanosecondsToTimestamp(
        absl::ToUnixNanos(now));
    const Planner& planner = *session->planner;
    absl::Status stored = store_->Insert(
        session->id, session->token_sha256, pomcpe::Seal(spec),
        SealedState(0, {}, planner.Checkpoint(), planner.terminal()), now);
    if (!stored.ok()) return stored;
  }
  absl::StatusOr<std::shared_ptr<Session>> held =
      memory_.Add(session, /*make_room=*/store_ != nullptr);
  if (!held.ok()) {
    if (store_ != nullptr) (void)store_->Delete(session->id);
    return held.status();
  }
  created.session = std::move(session);
  return created;
}

absl::StatusOr<std::shared_ptr<Session>> DurableSessions::Find(
    const std::string& id, const std::vector<std::string>& tokens,
    const Interrupted& interrupted) {
  absl::StatusOr<std::shared_ptr<Session>> session = memory_.Find(id);
  if (!session.ok()) {
    if (store_ == nullptr || session.status().code() != absl::StatusCode::kNotFound) {
      return session.status();
    }
    return Restore(id, tokens, interrupted);
  }
  if (absl::Status owner = CheckSessionToken(tokens, (*session)->token_sha256); !owner.ok()) {
    return owner;
  }
  return session;
}

absl::StatusOr<std::shared_ptr<Session>> DurableSessions::Restore(
    const std::string& id, const std::vector<std::string>& tokens,
    const Interrupted& interrupted) {
  absl::StatusOr<StoredSession> record = store_->Load(id);
  if (!record.ok()) return record.status();
  v1::SessionSpec spec;
  if (absl::Status s = Unseal(record->spec, What(id, "spec"), &spec); !s.ok()) {
    return CannotRestore(id, MarkSessionStore(s));
  }
  if (spec.session_id() != id || spec.format() != 1) {
    return CannotRestore(id, absl::DataLossError(absl::StrCat(
                                 "its stored spec is of session '", spec.session_id(),
                                 "', format ", spec.format())));
  }
  // Nothing is built for a caller who does not own the session.
  if (absl::Status owner = CheckSessionToken(tokens, spec.token_sha256()); !owner.ok()) {
    return owner;
  }
  v1::SessionState state;
  if (absl::Status s = Unseal(record->state, What(id, "state"), &state); !s.ok()) {
    return CannotRestore(id, MarkSessionStore(s));
  }
  absl::StatusOr<RootCheckpoint> checkpoint = CheckpointOf(state, What(id, "state"));
  if (!checkpoint.ok()) return CannotRestore(id, MarkSessionStore(checkpoint.status()));
  absl::StatusOr<Built> built = build_(spec.request(), interrupted);
  if (!built.ok()) {
    // A load the caller stopped says so; the record is not at fault.
    const absl::StatusCode code = built.status().code();
    if (code == absl::StatusCode::kCancelled || code == absl::StatusCode::kDeadlineExceeded) {
      return built.status();
    }
    return CannotRestore(id, NameDomain(built.status(), spec.request().domain()));
  }
  if (built->model_file_sha256 != spec.model_file_sha256()) {
    return CannotRestore(id, absl::FailedPreconditionError(
                                 "its model file under --models_dir has changed since the "
                                 "session was created"));
  }
  if (absl::Status s = built->planner->Restore(*checkpoint, state.steps()); !s.ok()) {
    // A model that throws says nothing of the stored belief, which stays
    // for the next try.
    if (IsModelFault(s)) return CannotRestore(id, NameDomain(s, spec.request().domain()));
    return CannotRestore(
        id, absl::DataLossError(absl::StrCat("its stored belief does not fit its model: ",
                                             s.message())));
  }
  auto session = std::make_shared<Session>(id, spec.token_sha256(), spec.request().domain(),
                                           spec.request().params(), built->model);
  {
    MutexLock lock(&session->mu);
    session->planner = std::move(built->planner);
    session->steps = state.steps();
    session->history = HistoryOf(state);
    session->version = record->version;
    session->last_used = absl::Now();
    session->store_touched = record->last_write;
  }
  return memory_.Add(std::move(session), /*make_room=*/true);
}

absl::Status DurableSessions::Reload(Session& s) {
  absl::StatusOr<StoredSession> record = store_->LoadState(s.id);
  if (!record.ok()) {
    if (record.status().code() == absl::StatusCode::kNotFound) (void)memory_.Remove(s.id);
    return record.status();
  }
  v1::SessionState state;
  const std::string what = What(s.id, "state");
  if (absl::Status u = Unseal(record->state, what, &state); !u.ok()) return MarkSessionStore(u);
  absl::StatusOr<RootCheckpoint> checkpoint = CheckpointOf(state, what);
  if (!checkpoint.ok()) return MarkSessionStore(checkpoint.status());
  if (absl::Status r = s.planner->Restore(*checkpoint, state.steps()); !r.ok()) {
    if (IsModelFault(r)) return r;
    return SessionStoreError(absl::StatusCode::kDataLoss,
                             absl::StrCat(what, " does not fit the session's model: ", r.message()));
  }
  s.steps = state.steps();
  s.history = HistoryOf(state);
  s.version = record->version;
  s.store_touched = record->last_write;
  return absl::OkStatus();
}

absl::Status DurableSessions::Refresh(Session& s) {
  absl::StatusOr<int64_t> version = store_->Version(s.id);
  if (!version.ok()) {
    if (version.status().code() == absl::StatusCode::kNotFound) {
      (void)memory_.Remove(s.id);
      return absl::NotFoundError(absl::StrCat("no session '", s.id, "' (it was deleted)"));
    }
    return version.status();
  }
  return *version == s.version ? absl::OkStatus() : Reload(s);
}

absl::Status DurableSessions::Sync(Session& s) {
  const absl::Time now = absl::Now();
  s.last_used = now;
  if (store_ == nullptr) return absl::OkStatus();
  if (absl::Status r = Refresh(s); !r.ok()) return r;
  if (idle_timeout_ > absl::ZeroDuration() && now - s.store_touched > TouchInterval(idle_timeout_)) {
    // Only keeps the record from expiring; a failure here costs nothing now.
    if (store_->Touch(s.id, s.token_sha256, now).ok()) s.store_touched = now;
  }
  return absl::OkStatus();
}

absl::StatusOr<DurableSessions::Applied> DurableSessions::Advance(Session& s, int action,
                                                                  const Observation& observation,
                                                                  std::optional<int> step,
                                                                  BeliefSummary* belief,
                                                                  int top_k) {
  s.last_used = absl::Now();
  // The compare-and-swap finds a stale copy by itself, so the usual step
  // costs one store call; only an answer other than "applied" (a step
  // mismatch, a retry, the planner's refusal) is first checked against the
  // store's version, since a stale copy would give it wrongly.
  bool current = store_ == nullptr;
  auto refresh = [&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(s.mu) {
    current = true;
    return Refresh(s);
  };
  // A lost compare-and-swap reloads and decides again; another replica
  // would have to win every round for this to give up.
  for (int round = 0;; ++round) {
    if (step.has_value() && *step != s.steps) {
      if (!current) {
        if (absl::Status r = refresh(); !r.ok()) return r;
        continue;
      }
      if (*step == s.steps - 1 && !s.history.empty() &&
          s.history.back() == HistoryStep{action, observation}) {
        if (belief != nullptr) *belief = s.planner->Belief(top_k);
        return Applied::kAlready;
      }
      return absl::FailedPreconditionError(absl::StrFormat(
          "this Advance is for step %d, but session '%s' is at step %d%s", *step, s.id, s.steps,
          *step < s.steps ? " (that step was applied with another action or observation)" : ""));
    }
    absl::StatusOr<PendingAdvance> pending = s.planner->PrepareAdvance(action, observation);
    if (!pending.ok()) {
      if (!current) {
        if (absl::Status r = refresh(); !r.ok()) return r;
        continue;
      }
      return pending.status();
    }
    if (belief != nullptr) *belief = pending->Summary(*s.model, top_k);
    if (store_ != nullptr) {
      const absl::Time now = absl::Now();
      s.history.push_back(HistoryStep{action, observation});
      const std::string state =
          SealedState(s.steps + 1, s.history, pending->Checkpoint(), pending->terminal);
      s.history.pop_back();
      absl::Status swapped = store_->CompareAndSwap(s.id, s.token_sha256, s.version, state, now);
      if (swapped.code() == absl::StatusCode::kAborted && round < 3) {
        if (absl::Status r = Reload(s); !r.ok()) return r;
        current = true;
        continue;
      }
      if (swapped.code() == absl::StatusCode::kNotFound) (void)memory_.Remove(s.id);
      if (!swapped.ok()) return swapped;
      ++s.version;
      s.store_touched = now;
    }
    s.planner->CommitAdvance(*std::move(pending));
    ++s.steps;
    s.history.push_back(HistoryStep{action, observation});
    return Applied::kNow;
  }
}

absl::Status DurableSessions::Delete(const std::string& id) {
  if (store_ != nullptr) {
    absl::Status deleted = store_->Delete(id);
    // Gone from the store already (another replica, the idle sweep): then
    // only this copy is left to drop.
    if (!deleted.ok() && deleted.code() != absl::StatusCode::kNotFound) return deleted;
  }
  absl::Status removed = memory_.Remove(id);
  return store_ != nullptr && removed.code() == absl::StatusCode::kNotFound ? absl::OkStatus()
                                                                            : removed;
}

std::vector<std::shared_ptr<Session>> DurableSessions::List(
    const std::vector<std::string>& tokens) {
  std::vector<std::shared_ptr<Session>> mine;
  for (std::shared_ptr<Session>& s : memory_.List()) {
    if (CheckSessionToken(tokens, s->token_sha256).ok()) mine.push_back(std::move(s));
  }
  if (store_ == nullptr) return mine;
  for (const std::string& token : tokens) {
    absl::StatusOr<std::string> id = store_->SessionForToken(Sha256(token));
    if (!id.ok()) continue;
    bool listed = false;
    for (const std::shared_ptr<Session>& s : mine) listed |= s->id == *id;
    if (listed) continue;
    absl::StatusOr<std::shared_ptr<Session>> restored = Find(*id, tokens);
    if (restored.ok()) mine.push_back(*std::move(restored));
  }
  return mine;
}

}  // namespace pomcpe
