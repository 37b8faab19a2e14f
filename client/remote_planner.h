// Copyright 2026 The pomcpe Authors.
//
// One session on a pomcpe-server behind the experiment runner's
// EpisodePlanner interface (experiment/runner.h), so that `pomcpe run`
// plays episodes against a server exactly as pomcpe-experiment plays them
// in-process: the world is simulated here, the server plans.

#ifndef POMCPE_CLIENT_REMOTE_PLANNER_H_
#define POMCPE_CLIENT_REMOTE_PLANNER_H_

#include <fstream>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "pomcpe/client/connection.h"
#include "pomcpe/client/session.h"
#include "experiment/runner.h"
#include "port/mutex.h"
#include "pomcpe/v1/planner_service.pb.h"

namespace pomcpe {

// Where whole episodes' steps are written: one line per episode,
// "SESSION_ID a:o a:o ...", as episodes end (from any thread).
class HistoryFile {
 public:
  explicit HistoryFile(const std::string& path) : out_(path) {}
  bool ok() const {
    MutexLock lock(&mu_);
    return static_cast<bool>(out_);
  }
  void Write(const std::string& id, const std::vector<std::string>& steps);

 private:
  mutable Mutex mu_;
  std::ofstream out_ ABSL_GUARDED_BY(mu_);
};

struct RemotePlannerOptions {
  // Leave the session on the server when the planner is destroyed (it then
  // expires after the server's idle timeout); else delete it.
  bool keep_session = false;
  // Where the episode's steps are written when the planner is destroyed
  // (null: nowhere).
  HistoryFile* history = nullptr;
};

class RemotePlanner final : public EpisodePlanner {
 public:
  // `session` is the one to plan with; every Plan asks for `time_budget`
  // and/or `max_simulations`. Calls go through its connection's retries.
  RemotePlanner(RemoteSession session, absl::Duration time_budget, int64_t max_simulations,
                RemotePlannerOptions options);
  ~RemotePlanner() override;

  absl::StatusOr<PlanResult> Plan() override;
  // Sends the step with its number, so that a retry after a lost answer (a
  // replica that died after its store had the step) is answered, not
  // applied again.
  absl::Status Advance(int action, const Observation& observation) override;

 private:
  RemoteSession session_;
  absl::Duration time_budget_;
  int64_t max_simulations_;
  RemotePlannerOptions options_;
  std::vector<std::string> steps_taken_;  // "action:observation" per step (values joined by ",")
};

}  // namespace pomcpe

#endif  // POMCPE_CLIENT_REMOTE_PLANNER_H_
