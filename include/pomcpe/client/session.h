// Copyright 2026 The pomcpe Authors.
//
// One session on a pomcpe-server, for a C++ agent: create it, ask for the
// best action, report each real step (with its number, so that a retry is
// never applied twice), read the belief and the top of the search tree.
// The messages are pomcpe.v1's (proto/pomcpe/v1/planner_service.proto is
// their reference). Calls that are safe to repeat ride through UNAVAILABLE
// with the connection's retries.
//
//   auto connection = pomcpe::Connection::Open({.address = "127.0.0.1:50051"});
//   pomcpe::v1::CreateSessionRequest request;
//   request.set_domain("tiger");
//   auto session = pomcpe::RemoteSession::Create(**connection, request);
//   auto plan = session->Plan(absl::Milliseconds(100));
//   session->Advance(plan->best_action_name(), "tiger_left");
//
// Errors are the server's status codes (INVALID_ARGUMENT names the bad
// field, NOT_FOUND an unknown session, FAILED_PRECONDITION an impossible
// observation or an ended episode, ...). Not thread-safe: one caller at a
// time per session.

#ifndef POMCPE_CLIENT_SESSION_H_
#define POMCPE_CLIENT_SESSION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "pomcpe/client/connection.h"
#include "pomcpe/v1/planner_service.pb.h"

namespace pomcpe {

class RemoteSession {
 public:
  // A new session as `request` asks (domain, parameters, planner). Retried
  // on UNAVAILABLE: an answer lost with a replica leaves an unused session,
  // which the server's idle timeout removes. `connection` must outlive it.
  static absl::StatusOr<RemoteSession> Create(Connection& connection,
                                              const pomcpe::v1::CreateSessionRequest& request);
  // A session created elsewhere (another process, before a restart), by its
  // handle and the step it is at.
  static RemoteSession Resume(Connection& connection, SessionHandle handle, int steps);

  // The best action after a search of `time_budget` and/or
  // `max_simulations` (at least one positive), with every action's
  // statistics.
  absl::StatusOr<pomcpe::v1::PlanResponse> Plan(absl::Duration time_budget,
                                                int64_t max_simulations = 0);
  // The real step: the action taken and the observation seen, by index or
  // by name. The new belief, the step count and whether the episode ended.
  absl::StatusOr<pomcpe::v1::AdvanceResponse> Advance(int action, int observation);
  absl::StatusOr<pomcpe::v1::AdvanceResponse> Advance(const std::string& action,
                                                      const std::string& observation);
  // For a domain with vector observations (DomainDescription's
  // observation_dimensions above 0): the observation's values.
  absl::StatusOr<pomcpe::v1::AdvanceResponse> Advance(int action,
                                                      const std::vector<double>& observation);
  // The root belief's `top_k` most probable states (at most 1000).
  absl::StatusOr<pomcpe::v1::Belief> Belief(int top_k = 10);
  // The top of the search tree: `max_depth` action levels, at most
  // `max_nodes` nodes (the server allows 10 000).
  absl::StatusOr<pomcpe::v1::Tree> Tree(int max_depth = 2, int max_nodes = 200);
  // Deletes the session on the server.
  absl::Status Delete();

  const SessionHandle& handle() const { return handle_; }
  int steps() const { return steps_; }
  // CreateSession's answer: the model's description and the planner's
  // settings in force (empty for a resumed session).
  const pomcpe::v1::Session& created() const { return created_; }

 private:
  RemoteSession(Connection& connection, SessionHandle handle, int steps)
      : connection_(&connection), handle_(std::move(handle)), steps_(steps) {}
  absl::StatusOr<pomcpe::v1::AdvanceResponse> Send(pomcpe::v1::AdvanceRequest request);

  Connection* connection_;
  SessionHandle handle_;
  int steps_ = 0;  // Advance calls applied so far
  pomcpe::v1::Session created_;
};

}  // namespace pomcpe

#endif  // POMCPE_CLIENT_SESSION_H_
