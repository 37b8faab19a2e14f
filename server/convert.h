// Copyright 2026 The pomcpe Authors.
//
// The service's messages (proto/pomcpe/v1/planner_service.proto) to and
// from the planner's and the domains' types: what a handler reads from a
// request, validated, and what it writes into a response. Nothing here
// touches a session or a call: every function is a plain conversion, with
// its refusals (INVALID_ARGUMENT naming the field, marked AtServerLimit
// where a server limit refused it).

#ifndef POMCPE_SERVER_CONVERT_H_
#define POMCPE_SERVER_CONVERT_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "planner/options.h"
#include "planner/planner.h"
#include "planner/results.h"
#include "pomcpe/model.h"
#include "pomcpe/v1/planner_service.pb.h"

namespace pomcpe {

// What a Plan request may ask for on this server.
struct BudgetLimits {
  absl::Duration max_time;  // --max_budget
  int64_t max_simulations;
};

// The request's time budget and simulation count as a Budget (no deadline:
// the caller's call sets it). INVALID_ARGUMENT for a negative time, a time
// or count past the limits, or neither given.
absl::StatusOr<Budget> BudgetOf(const pomcpe::v1::PlanRequest& request, const BudgetLimits& limits);

// A PlanStream's report interval: 100 ms when not given; at least 1 ms.
absl::StatusOr<absl::Duration> ReportIntervalOf(const pomcpe::v1::PlanStreamRequest& request);

// The action and the observation of an Advance request, by name or index,
// as the model's indices, or a vector model's observation values.
// INVALID_ARGUMENT when neither form is given, for a name the model does
// not have (listing some it does), an index out of range, values for a
// model with indexed observations, or an index or name for one with vector
// observations (the values' count and finiteness Planner::Advance checks).
absl::StatusOr<int> ActionOf(const Model& model, const pomcpe::v1::AdvanceRequest& request);
absl::StatusOr<Observation> ObservationOf(const Model& model,
                                          const pomcpe::v1::AdvanceRequest& request);

// A GetTree request's query: max_depth in [1, 100] (default 2), max_nodes
// in [1, 10000] (default 200, the limit), min_visits >= 0.
absl::StatusOr<TreeQuery> TreeQueryOf(const pomcpe::v1::GetTreeRequest& request);

// The model as DescribeDomain shows it. Observation and state names only
// for spaces of at most 10 000 (a plugin's observation space may have
// millions of values: listing them would make a reply of gigabytes).
void Describe(const Model& model, const std::string& domain, const std::string& params,
              pomcpe::v1::DomainDescription* out);
// Every built-in and plugin domain with its parameters (ListDomains).
void ListDomains(pomcpe::v1::ListDomainsResponse* out);
// The root belief: entropy, particles and the `top_k` most probable states.
void FillBelief(const Planner& planner, int top_k, pomcpe::v1::Belief* out);
void FillBelief(const BeliefSummary& belief, pomcpe::v1::Belief* out);
// A search's result: recommendation, per-action statistics, counts.
void FillPlan(const Model& model, const PlanResult& result, pomcpe::v1::PlanResponse* out);
// A duration as the messages carry it.
google::protobuf::Duration ProtoDuration(absl::Duration d);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_CONVERT_H_
