// Copyright 2026 The pomcpe Authors.
//
// Tiger (Kaelbling, Littman & Cassandra, 1998). A tiger is behind the left or
// the right door. Listening costs 1 and reports the tiger's side correctly
// with probability 0.85; opening the tiger's door costs 100, opening the other
// pays 10; after either door is opened the tiger is placed anew, 50/50, and
// the observation is uninformative. gamma = 0.95. There are no terminal
// states: an episode ends at the runner's step limit.
//
// States: 0 = tiger left, 1 = tiger right. Actions: listen, open_left,
// open_right. Observations: tiger_left, tiger_right (what was heard).
//
// With `mdp_rollout` the model offers the fully observed MDP's greedy policy
// as its rollout policy (open the door without the tiger), the policy a
// .pomdp file's model computes for itself (rollout=mdp). A random rollout
// here opens the tiger's door a third of the time whatever the belief, so
// its return is the same from either state in expectation and differs only
// by noise of +-100 per door; the MDP's rollout returns 10 per step from
// either state, without noise.

#ifndef POMCPE_DOMAINS_TIGER_H_
#define POMCPE_DOMAINS_TIGER_H_

#include <string>

#include "pomcpe/model.h"

namespace pomcpe {

class Tiger final : public Model {
 public:
  enum Action { kListen = 0, kOpenLeft, kOpenRight };
  enum TigerSide { kTigerLeft = 0, kTigerRight = 1 };

  explicit Tiger(double listen_accuracy = 0.85, bool mdp_rollout = false)
      : listen_accuracy_(listen_accuracy), mdp_rollout_(mdp_rollout) {}

  std::string name() const override { return "tiger"; }
  int num_actions() const override { return 3; }
  int num_observations() const override { return 2; }
  int64_t num_states() const override { return 2; }
  std::string ActionName(int a) const override;
  std::string ObservationName(int o) const override;
  std::string StateToString(State s) const override;
  double discount() const override { return 0.95; }
  double min_reward() const override { return -100; }
  double max_reward() const override { return 10; }
  bool episodic() const override { return false; }
  State SampleInitialState(Rng& rng) const override;
  StepResult Step(State s, int action, Rng& rng) const override;
  // Step bound statically (Model::Rollout).
  RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                        Rng& rng) const override;
  bool IsTerminal(State) const override { return false; }
  bool has_rollout_policy() const override { return mdp_rollout_; }
  int RolloutAction(State s, uint64_t /*memory*/, Rng& /*rng*/) const override {
    return s == kTigerLeft ? kOpenRight : kOpenLeft;
  }

  bool enumerable() const override { return true; }
  std::vector<State> States() const override;
  std::vector<std::pair<State, double>> InitialDistribution() const override;
  std::vector<Transition> Transitions(State s, int action) const override;

  double listen_accuracy() const { return listen_accuracy_; }

 private:
  double listen_accuracy_;
  bool mdp_rollout_;
};

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_TIGER_H_
