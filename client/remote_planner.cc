// Copyright 2026 The pomcpe Authors.

#include "client/remote_planner.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "google/protobuf/util/time_util.h"

namespace pomcpe {
namespace {

using google::protobuf::util::TimeUtil;

absl::Status ToAbsl(const grpc::Status& s) {
  return absl::Status(static_cast<absl::StatusCode>(s.error_code()), s.error_message());
}

}  // namespace

void HistoryFile::Write(const std::string& id, const std::vector<std::string>& steps) {
  MutexLock lock(&mu_);
  out_ << id;
  for (const std::string& step : steps) out_ << " " << step;
  out_ << std::endl;
}

void DeleteQuietly(Connection& client, const SessionHandle& session) {
  v1::DeleteSessionRequest request;
  request.set_session_id(session.id);
  v1::DeleteSessionResponse r;
  (void)client.api().DeleteSession(client.Context({session.token}).get(), request, &r);
}

RemotePlanner::RemotePlanner(Connection& client, std::string session, v1::PlanRequest plan,
                             RemotePlannerOptions options)
    : client_(client),
      session_(SessionHandle::Parse(session)),
      plan_(std::move(plan)),
      options_(options) {
  plan_.set_session_id(session_.id);
}

RemotePlanner::~RemotePlanner() {
  if (options_.history != nullptr) options_.history->Write(session_.id, steps_taken_);
  if (!options_.keep_session) DeleteQuietly(client_, session_);
}

absl::StatusOr<PlanResult> RemotePlanner::Plan() {
  v1::PlanResponse r;
  grpc::Status s = client_.Retry({session_.token}, [&](grpc::ClientContext* context) {
    return client_.api().Plan(context, plan_, &r);
  });
  if (!s.ok()) return ToAbsl(s);
  PlanResult out;
  out.best_action = r.best_action();
  out.simulations = r.simulations();
  out.elapsed = absl::Nanoseconds(TimeUtil::DurationToNanoseconds(r.elapsed()));
  out.nodes = r.nodes();
  out.max_depth = r.max_depth();
  for (const v1::ActionStatistics& a : r.actions()) {
    out.actions.push_back({a.action(), a.visits(), a.q(), a.dh(), a.max_dh()});
  }
  return out;
}

absl::Status RemotePlanner::Advance(int action, int observation) {
  v1::AdvanceRequest request;
  request.set_session_id(session_.id);
  request.set_action_index(action);
  request.set_observation_index(observation);
  request.set_step(steps_);
  v1::AdvanceResponse r;
  absl::Status s = ToAbsl(client_.Retry({session_.token}, [&](grpc::ClientContext* context) {
    return client_.api().Advance(context, request, &r);
  }));
  if (s.ok()) {
    steps_ = r.steps();
    steps_taken_.push_back(absl::StrCat(action, ":", observation));
  }
  return s;
}

}  // namespace pomcpe
