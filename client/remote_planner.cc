// Copyright 2026 The pomcpe Authors.

#include "client/remote_planner.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/util/time_util.h"

namespace pomcpe {
namespace {

using google::protobuf::util::TimeUtil;

}  // namespace

void HistoryFile::Write(const std::string& id, const std::vector<std::string>& steps) {
  MutexLock lock(&mu_);
  out_ << id;
  for (const std::string& step : steps) out_ << " " << step;
  out_ << std::endl;
}

RemotePlanner::RemotePlanner(RemoteSession session, absl::Duration time_budget,
                             int64_t max_simulations, RemotePlannerOptions options)
    : session_(std::move(session)),
      time_budget_(time_budget),
      max_simulations_(max_simulations),
      options_(options) {}

RemotePlanner::~RemotePlanner() {
  if (options_.history != nullptr) options_.history->Write(session_.handle().id, steps_taken_);
  // A delete that fails is ignored: a session left behind expires after
  // the server's idle timeout.
  if (!options_.keep_session) (void)session_.Delete();
}

absl::StatusOr<PlanResult> RemotePlanner::Plan() {
  absl::StatusOr<v1::PlanResponse> r = session_.Plan(time_budget_, max_simulations_);
  if (!r.ok()) return r.status();
  PlanResult out;
  out.best_action = r->best_action();
  out.simulations = r->simulations();
  out.elapsed = absl::Nanoseconds(TimeUtil::DurationToNanoseconds(r->elapsed()));
  out.nodes = r->nodes();
  out.max_depth = r->max_depth();
  for (const v1::ActionStatistics& a : r->actions()) {
    out.actions.push_back({a.action(), a.visits(), a.q(), a.dh(), a.max_dh()});
  }
  return out;
}

absl::Status RemotePlanner::Advance(int action, const Observation& observation) {
  const bool values = !observation.values.empty();
  absl::StatusOr<v1::AdvanceResponse> r = values ? session_.Advance(action, observation.values)
                                                 : session_.Advance(action, observation.index);
  if (!r.ok()) return r.status();
  steps_taken_.push_back(absl::StrCat(action, ":",
                                      values ? absl::StrJoin(observation.values, ",")
                                             : absl::StrCat(observation.index)));
  return absl::OkStatus();
}

}  // namespace pomcpe
