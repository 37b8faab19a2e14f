// Copyright 2026 The pomcpe Authors.

#include "domains/tiger.h"

namespace pomcpe {

std::string Tiger::ActionName(int a) const {
  static constexpr const char* kNames[3] = {"listen", "open_left", "open_right"};
  return kNames[a];
}

std::string Tiger::ObservationName(int o) const {
  return o == kTigerLeft ? "tiger_left" : "tiger_right";
}

std::string Tiger::StateToString(State s) const {
  return s == kTigerLeft ? "tiger_left" : "tiger_right";
}

State Tiger::SampleInitialState(Rng& rng) const { return rng.Uniform(2); }

StepResult Tiger::Step(State s, int action, Rng& rng) const {
  StepResult result{s, 0, 0, false, Outcome::kNone};
  if (action == kListen) {
    result.reward = -1;
    const bool correct = rng.Bernoulli(listen_accuracy_);
    result.observation = static_cast<int>(correct ? s : 1 - s);
    return result;
  }
  const State opened = action == kOpenLeft ? kTigerLeft : kTigerRight;
  const bool found_tiger = opened == s;
  result.reward = found_tiger ? -100 : 10;
  result.outcome = found_tiger ? Outcome::kFailure : Outcome::kSuccess;
  result.next = rng.Uniform(2);
  result.observation = static_cast<int>(rng.Uniform(2));
  return result;
}

std::vector<State> Tiger::States() const { return {kTigerLeft, kTigerRight}; }

std::vector<std::pair<State, double>> Tiger::InitialDistribution() const {
  return {{kTigerLeft, 0.5}, {kTigerRight, 0.5}};
}

std::vector<Transition> Tiger::Transitions(State s, int action) const {
  if (action == kListen) {
    std::vector<Transition> out;
    if (listen_accuracy_ > 0) out.push_back({s, static_cast<int>(s), -1, listen_accuracy_});
    if (listen_accuracy_ < 1) out.push_back({s, static_cast<int>(1 - s), -1, 1 - listen_accuracy_});
    return out;
  }
  const State opened = action == kOpenLeft ? kTigerLeft : kTigerRight;
  const double reward = opened == s ? -100 : 10;
  std::vector<Transition> out;
  for (State next : {kTigerLeft, kTigerRight}) {
    for (int o : {0, 1}) out.push_back({next, o, reward, 0.25});
  }
  return out;
}

Model::RolloutReturn Tiger::Rollout(State s, uint64_t memory, int max_steps, double gamma,
                               Rng& rng) const {
  return RunRollout(*this, s, memory, max_steps, gamma, rng);
}

}  // namespace pomcpe
