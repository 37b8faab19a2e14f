// Copyright 2026 The pomcpe Authors.
//
// A parsed .pomdp file behind the generative interface. Step(s, a) draws
// s' ~ T(a, s, .), then o ~ O(a, s', .), then pays R(a, s, s', o): in that
// order, because rewards may depend on the next state and the observation
// (cheese, hallway, 1d.noisy, web-ad). Per step that is two O(1) row draws
// and one array read: the file's reward rules are compiled at load time into
// one reward per non-zero transition, or one per observation where the file
// makes the reward depend on it.
//
// States are the file's state indices. The format has no terminal states, so
// an episode ends at the runner's step limit (--max_steps), and goal rows
// that "reset" restart the task as the file says.

#ifndef POMCPE_DOMAINS_POMDP_FILE_FILE_MODEL_H_
#define POMCPE_DOMAINS_POMDP_FILE_FILE_MODEL_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pomcpe/model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/pomdp_file/row_sampler.h"

namespace pomcpe {

struct FileModelOptions {
  RowSampling sampling = RowSampling::kAlias;
  // Roll out with the policy of the fully observable MDP underneath the file
  // (value iteration at load time; the rollout sees the sampled state, as
  // POMDPs.jl's FORollout does) instead of uniformly random actions.
  bool mdp_rollout = false;
  // What compiling may cost: max_compiled_rewards, max_compile_writes and
  // max_value_iteration_work (value iteration also stops when a sweep
  // changes no value by more than 1e-9 of the reward range), polling
  // `interrupted` as it goes.
  PomdpLimits limits;
};

class FileModel final : public Model {
 public:
  // INVALID_ARGUMENT, naming the limit, when the reward rules are too costly
  // to compile; the status of options.limits.interrupted when it stops the
  // load.
  static absl::StatusOr<std::unique_ptr<FileModel>> Create(
      Pomdp pomdp, const FileModelOptions& options = FileModelOptions());

  // The samplers point into the model: it stays where Create() put it.
  FileModel(const FileModel&) = delete;
  FileModel& operator=(const FileModel&) = delete;

  std::string name() const override { return "pomdp_file"; }
  int num_actions() const override { return pomdp_.num_actions; }
  int num_observations() const override { return pomdp_.num_observations; }
  int64_t num_states() const override { return pomdp_.num_states; }
  std::string ActionName(int a) const override { return pomdp_.ActionName(a); }
  std::string ObservationName(int o) const override { return pomdp_.ObservationName(o); }
  std::string StateToString(State s) const override {
    return pomdp_.StateName(static_cast<int>(s));
  }
  // pomdp-solve accepts a discount of 0; the planner needs gamma > 0, so a
  // zero discount plans one step ahead with gamma = 1e-9.
  double discount() const override { return pomdp_.discount > 0 ? pomdp_.discount : 1e-9; }
  double min_reward() const override { return min_reward_; }
  double max_reward() const override { return max_reward_; }
  bool episodic() const override { return false; }
  bool IsTerminal(State) const override { return false; }

  State SampleInitialState(Rng& rng) const override {
    return static_cast<State>(start_.col[start_sampler_.Sample(0, rng)]);
  }

  StepResult Step(State s, int action, Rng& rng) const override {
    const int64_t base = int64_t{action} * pomdp_.num_states;
    const int64_t k = transition_sampler_.Sample(base + static_cast<int64_t>(s), rng);
    const int32_t next = pomdp_.transition.col[k];
    const int64_t j = observation_sampler_.Sample(base + next, rng);
    const int32_t o = pomdp_.observation.col[j];
    const int64_t slot = reward_slot_[k];
    const double reward = slot < 0 ? reward_[k] : reward_by_observation_[slot + o];
    return StepResult{static_cast<State>(next), o, reward, false, Outcome::kNone};
  }

  RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                        Rng& rng) const override {
    return RunRollout(*this, s, memory, max_steps, gamma, rng);
  }

  bool has_rollout_policy() const override { return !mdp_action_.empty(); }
  int RolloutAction(State s, uint64_t /*memory*/, Rng& /*rng*/) const override {
    return mdp_action_[s];
  }

  bool enumerable() const override { return true; }
  std::vector<State> States() const override;
  std::vector<std::pair<State, double>> InitialDistribution() const override;
  std::vector<Transition> Transitions(State s, int action) const override;

  const Pomdp& pomdp() const { return pomdp_; }
  RowSampling sampling() const { return transition_sampler_.method(); }
  // Memory held by the model, for the benchmarks.
  int64_t bytes() const;

 private:
  explicit FileModel(Pomdp pomdp) : pomdp_(std::move(pomdp)) {}
  absl::Status CompileRewards(const PomdpLimits& limits);
  absl::Status SolveUnderlyingMdp(const PomdpLimits& limits);

  Pomdp pomdp_;
  SparseRows start_;  // one row: the start distribution's support
  RowSampler start_sampler_;
  RowSampler transition_sampler_;
  RowSampler observation_sampler_;
  // Per non-zero transition k: the reward, or (slot >= 0) the first of |O|
  // rewards indexed by observation.
  std::vector<double> reward_;
  std::vector<int64_t> reward_slot_;
  std::vector<double> reward_by_observation_;
  std::vector<int32_t> mdp_action_;  // per state, when rolling out with the MDP policy
  double min_reward_ = 0;
  double max_reward_ = 0;
};

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_POMDP_FILE_FILE_MODEL_H_
