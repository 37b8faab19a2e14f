// Copyright 2026 The pomcpe Authors.
//
// The generative-model interface: the one boundary between the search
// (planner/) and the worlds it plans in (domains/, and domain plugins built
// against the installed SDK, pomcpe/plugin.h). The planner only ever calls
// what is declared here; a domain never sees the planner. This header,
// pomcpe/random.h and pomcpe/plugin.h are the SDK: a change that a model
// compiled against the old ones would misread raises
// kDomainPluginAbiVersion.
//
// A model is a black-box simulator G(s, a) -> (s', o, r, terminal) in the
// sense of Silver & Veness (2010), plus an initial-state sampler and names for
// its actions and observations.
//
// What every model must guarantee (the planner's correctness and a
// session's reproducibility rest on it):
//  - Determinism: all randomness comes from the Rng argument; the same
//    state, action and generator state give the same result on every run
//    and every machine (so no std::*_distribution, whose algorithms vary).
//  - Thread safety: immutable after construction; every method is const
//    and may be called from several threads at once (a session searches
//    with several threads, and sessions share a model).
//  - States are 64-bit values the model encodes as it likes (a room and a
//    heading, a position and a bit mask of rocks, an index into a table);
//    a particle is that value and nothing else, so everything a step needs
//    must be in it. IsValidState says which values the model can produce:
//    a session restored from a store checks its particles with it.
//  - Terminal states: Step's `terminal` equals IsTerminal(next); the planner
//    never steps from a terminal state; episodic() is true when any exist.
//  - Rewards: every Step's reward lies in [min_reward(), max_reward()], a
//    range within +-1e100 (the planner refuses a model declaring more); the
//    planner scales its exploration constants by that range, so it should
//    be tight (the range of one step, not of an episode).
//  - Actions are 0 .. num_actions() - 1, each with a name, all available
//    in every state; discount() is in (0, 1].
//  - Observations are either indices 0 .. num_observations() - 1, each
//    with a name, or, for a model whose observation_dimensions() is above
//    0, vectors of that many finite doubles (a position fix, a sonar's
//    readings), which StepObserving draws and ObservationDensity weighs.

#ifndef POMCPE_MODEL_H_
#define POMCPE_MODEL_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pomcpe/random.h"

namespace pomcpe {

using State = uint64_t;

// What a step meant for the task, for success statistics only; the planner
// never reads it.
enum class Outcome : uint8_t {
  kNone = 0,
  kSuccess,  // e.g. Long Hallway's star, RockSample's exit, Tiger's gold door.
  kFailure,  // e.g. Long Hallway's trap, Tiger's tiger door.
};

struct StepResult {
  State next;
  // The observation's index; -1 from a model with vector observations,
  // whose StepObserving writes the vector instead.
  int observation;
  double reward;
  // True when `next` is terminal; must equal IsTerminal(next).
  bool terminal;
  Outcome outcome;
};

// An observation as a caller hands it to the planner: `index` for a model
// with indexed observations, or `values` (observation_dimensions() of them)
// for one with vector observations; the other is left empty (-1, none).
struct Observation {
  int index = -1;
  std::vector<double> values;

  static Observation Index(int o) { return Observation{o, {}}; }
  static Observation Values(std::vector<double> v) { return Observation{-1, std::move(v)}; }
};

// One outcome of a step and its probability, for models that can list them.
struct Transition {
  State next;
  int observation;
  double reward;
  double probability;
};

class Model {
 public:
  virtual ~Model() = default;

  // Short registry name, e.g. "long_hallway".
  virtual std::string name() const = 0;

  virtual int num_actions() const = 0;
  // The observations' count; 0 for a model with vector observations.
  virtual int num_observations() const = 0;
  // How many doubles one observation is, or 0 when observations are the
  // indices 0 .. num_observations() - 1. A model above 0 defines
  // StepObserving and ObservationDensity, and returns true from
  // has_observation_probability().
  virtual int observation_dimensions() const { return 0; }
  // Number of distinct states, or 0 when the model does not enumerate them.
  virtual int64_t num_states() const { return 0; }

  // Human-readable names; `a` / `o` must be in range.
  virtual std::string ActionName(int a) const = 0;
  virtual std::string ObservationName(int o) const = 0;
  // The observation whose ObservationName is `name`, or -1 when none is.
  // The default scans every observation; a model with more than a few
  // thousand overrides it by parsing the name (a client may name an
  // observation in Advance, and a scan of millions per call is a cost any
  // client could impose).
  virtual int ObservationIndex(const std::string& name) const {
    for (int o = 0; o < num_observations(); ++o) {
      if (ObservationName(o) == name) return o;
    }
    return -1;
  }
  virtual std::string StateToString(State s) const = 0;

  // The model's discount factor gamma in (0, 1].
  virtual double discount() const = 0;

  // Smallest and largest one-step reward. The planner derives its default
  // exploration constant from the range (Silver & Veness use c = max - min).
  virtual double min_reward() const = 0;
  virtual double max_reward() const = 0;

  // True when the model has terminal states, i.e. an episode may end before
  // its step limit. Used by the experiment runner's success statistics.
  virtual bool episodic() const = 0;

  virtual State SampleInitialState(Rng& rng) const = 0;

  // One step of the generative model. `s` must not be terminal.
  virtual StepResult Step(State s, int action, Rng& rng) const = 0;

  virtual bool IsTerminal(State s) const = 0;

  // One step of a model with vector observations: Step's result (with
  // observation -1), and the observation's observation_dimensions() values
  // written to `observation`. Step(s, a, rng) must give the same
  // distribution of next state, reward and end as this, and may skip
  // drawing the observation (rollouts never read it). The default, for a
  // model with indexed observations, is Step.
  virtual StepResult StepObserving(State s, int action, Rng& rng,
                                   double* /*observation*/) const {
    return Step(s, action, rng);
  }

  // True when `s` is a state this model could produce: what a session
  // restored from a store checks of every stored particle before stepping
  // from it. The default holds for models whose states are 0 .. num_states()
  // - 1 (and accepts anything when num_states() is 0); a model with another
  // encoding overrides it.
  virtual bool IsValidState(State s) const {
    return num_states() <= 0 || s < static_cast<State>(num_states());
  }

  // Rollout knowledge (Silver & Veness's "preferred actions"). A model may
  // keep a small digest of the action-observation history in 64 bits
  // (`memory`; InitialMemory() at the start of an episode), updated by UpdateMemory after
  // every step, and choose rollout actions from it and the state. The default
  // is the uniform random rollout policy, which needs no memory.
  virtual bool has_rollout_policy() const { return false; }
  virtual uint64_t InitialMemory() const { return 0; }
  virtual uint64_t UpdateMemory(uint64_t memory, int /*action*/,
                                int /*observation*/) const {
    return memory;
  }
  virtual int RolloutAction(State /*s*/, uint64_t /*memory*/, Rng& rng) const {
    return static_cast<int>(rng.Uniform(num_actions()));
  }

  // One rollout: at most `max_steps` steps from `s` (not terminal), each
  // action from RolloutAction and `memory` when has_rollout_policy(), else
  // uniform over the actions; stops after a terminal step. Returns the
  // rewards discounted by `gamma` from this state and the Step calls made.
  // The search spends most of its time here, so a model that is a `final`
  // class overrides it with RunRollout(*this, ...): the same loop with Step
  // bound statically and open to inlining. An override must draw from `rng`
  // exactly as RunRollout does, or seeded searches change.
  struct RolloutReturn {
    double value;
    int steps;
  };
  virtual RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                                Rng& rng) const;

  // The observation likelihood O(next, a, o), optional: the probability
  // that a Step taking action `a` and arriving in `next` yields observation
  // `o` (so a model whose observations depend on more than the action and
  // the next state cannot give it). When an observation space is so large
  // that a sampled step seldom repeats the observation an agent really got
  // (a laser's readings), matching observations exactly leaves the belief
  // empty; with the likelihood the planner advances by importance
  // resampling instead (planner/planner.h).
  //
  // For a model with vector observations, ObservationDensity is its form:
  // the density p(observation | next, a) of the observation_dimensions()
  // values at `observation`, with respect to any base measure that does not
  // depend on `next` (the planner only compares densities of one
  // observation under different states). Such a model must give it; it is
  // what weighs the particles below a widened observation node and what
  // updates the belief after a real step (planner/planner.h).
  virtual bool has_observation_probability() const { return false; }
  virtual double ObservationProbability(State /*next*/, int /*action*/,
                                        int /*observation*/) const {
    return 0;
  }
  virtual double ObservationDensity(State /*next*/, int /*action*/,
                                    const double* /*observation*/) const {
    return 0;
  }

  // Exact distributions, optional: what export to a .pomdp file and the tests
  // that hold Step() to its distribution need. A model that has them returns
  // true from enumerable(); the other three are then defined:
  //  - States(): every state, each once, in a fixed order (terminal ones too);
  //  - InitialDistribution(): the initial states with probability > 0;
  //  - Transitions(s, a): every outcome of Step(s, a) with probability > 0,
  //    each (next, observation) pair once; `s` must not be terminal.
  virtual bool enumerable() const { return false; }
  virtual std::vector<State> States() const { return {}; }
  virtual std::vector<std::pair<State, double>> InitialDistribution() const { return {}; }
  virtual std::vector<Transition> Transitions(State /*s*/, int /*action*/) const {
    return {};
  }
};

// The rollout Model::Rollout describes, for any model type: with a `final`
// FinalModel every call below binds statically.
template <typename FinalModel>
Model::RolloutReturn RunRollout(const FinalModel& model, State s, uint64_t memory,
                                int max_steps, double gamma, Rng& rng) {
  // A local generator can live in registers: stores to `rng` could alias
  // the model's fields and force them to be reloaded on every step.
  Rng local = rng;
  const bool knowledge = model.has_rollout_policy();
  const uint32_t num_actions = static_cast<uint32_t>(model.num_actions());
  Model::RolloutReturn out{0.0, 0};
  double discount = 1.0;
  while (out.steps < max_steps) {
    const int a = knowledge ? model.RolloutAction(s, memory, local)
                            : static_cast<int>(local.Uniform(num_actions));
    const StepResult r = model.Step(s, a, local);
    ++out.steps;
    out.value += discount * r.reward;
    if (r.terminal) break;
    if (knowledge) memory = model.UpdateMemory(memory, a, r.observation);
    s = r.next;
    discount *= gamma;
  }
  rng = local;
  return out;
}

inline Model::RolloutReturn Model::Rollout(State s, uint64_t memory, int max_steps,
                                           double gamma, Rng& rng) const {
  return RunRollout(*this, s, memory, max_steps, gamma, rng);
}

}  // namespace pomcpe

#endif  // POMCPE_MODEL_H_
