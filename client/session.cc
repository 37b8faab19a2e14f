// Copyright 2026 The pomcpe Authors.

#include "pomcpe/client/session.h"

#include <utility>

#include "google/protobuf/util/time_util.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;

absl::Status ToAbsl(const grpc::Status& s) {
  return absl::Status(static_cast<absl::StatusCode>(s.error_code()), s.error_message());
}

// `method` of the stub with `request`, through the connection's retries,
// carrying the session's token.
template <typename Response, typename Request, typename Method>
absl::StatusOr<Response> Call(Connection& connection, const std::string& token,
                              const Request& request, Method method) {
  Response response;
  const grpc::Status s = connection.Retry({token}, [&](grpc::ClientContext* context) {
    return (connection.api().*method)(context, request, &response);
  });
  if (!s.ok()) return ToAbsl(s);
  return response;
}

}  // namespace

absl::StatusOr<RemoteSession> RemoteSession::Create(Connection& connection,
                                                    const v1::CreateSessionRequest& request) {
  absl::StatusOr<v1::Session> created = Call<v1::Session>(
      connection, "", request, &v1::Planner::StubInterface::CreateSession);
  if (!created.ok()) return created.status();
  RemoteSession session(connection, SessionHandle::Of(*created), created->steps());
  session.created_ = *std::move(created);
  return session;
}

RemoteSession RemoteSession::Resume(Connection& connection, SessionHandle handle, int steps) {
  return RemoteSession(connection, std::move(handle), steps);
}

absl::StatusOr<v1::PlanResponse> RemoteSession::Plan(absl::Duration time_budget,
                                                     int64_t max_simulations) {
  v1::PlanRequest request;
  request.set_session_id(handle_.id);
  *request.mutable_time_budget() = google::protobuf::util::TimeUtil::NanosecondsToDuration(
      absl::ToInt64Nanoseconds(time_budget));
  request.set_max_simulations(max_simulations);
  return Call<v1::PlanResponse>(*connection_, handle_.token, request,
                                &v1::Planner::StubInterface::Plan);
}

absl::StatusOr<v1::AdvanceResponse> RemoteSession::Advance(int action, int observation) {
  v1::AdvanceRequest request;
  request.set_action_index(action);
  request.set_observation_index(observation);
  return Send(std::move(request));
}

absl::StatusOr<v1::AdvanceResponse> RemoteSession::Advance(int action,
                                                           const std::vector<double>& observation) {
  v1::AdvanceRequest request;
  request.set_action_index(action);
  for (double v : observation) request.mutable_observation_values()->add_values(v);
  return Send(std::move(request));
}

absl::StatusOr<v1::AdvanceResponse> RemoteSession::Advance(const std::string& action,
                                                           const std::string& observation) {
  v1::AdvanceRequest request;
  request.set_action_name(action);
  request.set_observation_name(observation);
  return Send(std::move(request));
}

absl::StatusOr<v1::AdvanceResponse> RemoteSession::Send(v1::AdvanceRequest request) {
  request.set_session_id(handle_.id);
  // With the step, a retry after a lost answer (a replica that died after
  // its store had the step) is answered, not applied again.
  request.set_step(steps_);
  absl::StatusOr<v1::AdvanceResponse> response = Call<v1::AdvanceResponse>(
      *connection_, handle_.token, request, &v1::Planner::StubInterface::Advance);
  if (response.ok()) steps_ = response->steps();
  return response;
}

absl::StatusOr<v1::Belief> RemoteSession::Belief(int top_k) {
  v1::GetBeliefRequest request;
  request.set_session_id(handle_.id);
  request.set_top_k(top_k);
  return Call<v1::Belief>(*connection_, handle_.token, request,
                          &v1::Planner::StubInterface::GetBelief);
}

absl::StatusOr<v1::Tree> RemoteSession::Tree(int max_depth, int max_nodes) {
  v1::GetTreeRequest request;
  request.set_session_id(handle_.id);
  request.set_max_depth(max_depth);
  request.set_max_nodes(max_nodes);
  return Call<v1::Tree>(*connection_, handle_.token, request,
                        &v1::Planner::StubInterface::GetTree);
}

absl::Status RemoteSession::Delete() {
  v1::DeleteSessionRequest request;
  request.set_session_id(handle_.id);
  v1::DeleteSessionResponse response;
  return ToAbsl(
      connection_->api().DeleteSession(connection_->Context({handle_.token}).get(), request,
                                       &response));
}

}  // namespace pomcpe
