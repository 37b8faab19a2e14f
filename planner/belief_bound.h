// Copyright 2026 The pomcpe Authors.
//
// A lower bound on the optimal value of a belief, for models that list their
// distributions (Model::enumerable()), to value the leaves of the search by
// what the belief there is worth instead of by a rollout from one state.
//
// Why: a rollout acts on the simulated state. A random one is noise; the
// fully observed MDP's policy knows the state, so it values every belief as
// if it were certain, and information, which changes nothing in the state,
// looks worthless. Where information is far from its use (walk to a sensor,
// walk back, then commit) neither leaf value points the search towards it.
// A bound that is a function of the belief is low where the agent would
// have to guess and high where it knows, and it rises along the way to the
// sensor, because the plans behind it walk there.
//
// The bound is the upper envelope of a set of alpha vectors,
//   V(b) = max_{alpha in Gamma} sum_s b(s) alpha(s),
// each alpha the value, from every state, of a conditional plan (or a lower
// estimate of it), so V(b) <= V*(b) for every belief:
//  - Gamma starts with one vector per action, the value of repeating that
//    action forever (a "blind" policy), evaluated from below by iterating
//    alpha <- R_a + gamma T_a alpha from min(0, R_min) / (1 - gamma);
//  - the beliefs reachable from the initial distribution are listed
//    breadth-first, every action and observation, up to half of
//    max_beliefs; if there are more, the rest come from simulated histories
//    as long as the horizon (random and QMDP-greedy actions at even odds,
//    observations drawn from their probabilities), so that beliefs far from
//    the start are backed up too;
//  - Perseus (Spaan & Vlassis, "Perseus: Randomized Point-based Value
//    Iteration for POMDPs", JAIR 24, 2005) improves Gamma by point-based
//    backups over those beliefs until the values settle or max_work is
//    spent. Each backup is the value of a one-step-longer plan, so the bound
//    stays a lower bound; the work is counted, not timed, so the bound and
//    every search that reads it are the same on every run.
// Terminal states are worth 0 (the episode is over).
//
// Beliefs here are sparse (state index, probability) lists. Update is the
// exact Bayes filter b'(s') ~ sum_s b(s) P(s', o | s, a), which the search
// runs along each simulation's path; it needs the model's Transitions, which
// must agree with Step (Model's contract).
//
// Immutable after Build: one bound serves every search thread and session of
// a model. Scratch is per thread.

#ifndef POMCPE_PLANNER_BELIEF_BOUND_H_
#define POMCPE_PLANNER_BELIEF_BOUND_H_

#include <cstdint>
#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "pomcpe/model.h"

namespace pomcpe {

class BeliefBound {
 public:
  struct Limits {
    // A model with more states, or more (state, action) outcomes, gets no
    // bound (FAILED_PRECONDITION): the tables and the backups grow with them.
    int64_t max_states = 20000;
    int64_t max_outcomes = 4'000'000;
    // The beliefs the backups improve the bound at.
    int max_beliefs = 1000;
    // The backups' work in multiply-adds (about a second's worth); Perseus
    // stops sooner once backing up every belief raises none by more than
    // 1e-9 of the reward range.
    int64_t max_work = 1'000'000'000;
  };

  struct Belief {
    std::vector<int32_t> states;
    std::vector<double> probabilities;
    void clear() {
      states.clear();
      probabilities.clear();
    }
  };

  // Per-thread working memory of FromSamples and Update.
  class Scratch {
   private:
    friend class BeliefBound;
    std::vector<double> mass;
    std::vector<int32_t> touched;
    // Successors: per observation, next states and their mass.
    std::vector<std::vector<std::pair<int32_t, double>>> per_obs;
    std::vector<int32_t> seen_obs;
    std::vector<int32_t> slot;
    std::vector<double> dots;  // one per alpha vector
  };

  // `gamma` in (0, 1): a discount of 1 has no finite blind values.
  // FAILED_PRECONDITION for a model that is not enumerable or is over the
  // limits, INVALID_ARGUMENT for gamma. `interrupted` (may be empty) is
  // asked every 10^7 multiply-adds; its first non-OK status ends the build
  // and is returned (a server's deadline for creating a session).
  static absl::StatusOr<std::shared_ptr<const BeliefBound>> Build(
      const Model& model, double gamma, const Limits& limits,
      const std::function<absl::Status()>& interrupted = nullptr);

  // The belief that gives each of `samples` the same weight. False if one
  // of them is not among the model's States().
  bool FromSamples(absl::Span<const State> samples, Scratch& scratch, Belief* out) const;
  // The belief after `action` and `observation` from b. False if the
  // observation has probability 0 there.
  bool Update(const Belief& b, int action, int observation, Scratch& scratch,
              Belief* out) const;
  // V(b), the bound; the first form allocates its working memory.
  double Value(const Belief& b) const;
  double Value(const Belief& b, Scratch& scratch) const;
  // The bound one step ahead of b with `action`:
  //   r(b, a) + gamma sum_o P(o | b, a) V(b^{a,o}),
  // a lower bound on the optimal Q(b, a).
  double Lookahead(const Belief& b, int action, Scratch& scratch) const;

  // The bound at the model's initial distribution, and the best value
  // there of repeating one action forever, where the backups started: the
  // two are equal when the backups raised nothing at the start.
  double initial_value() const { return initial_value_; }
  double blind_initial_value() const { return blind_initial_value_; }
  int num_vectors() const { return static_cast<int>(alphas_.size() / num_states_); }
  int64_t backups() const { return backups_; }
  int64_t work() const { return work_; }

 private:
  struct Outcome {
    int32_t next;
    int32_t observation;
    double probability;
  };
  class Builder;  // Build's working state (belief_bound_builder.cc)
  BeliefBound() = default;

  // The outcomes of (state i, action a), empty for a terminal state.
  absl::Span<const Outcome> Outcomes(int32_t i, int a) const {
    const size_t k = static_cast<size_t>(i) * num_actions_ + a;
    return absl::MakeConstSpan(outcomes_.data() + offsets_[k], offsets_[k + 1] - offsets_[k]);
  }
  // The successors of b under action a: for each observation with mass
  // (scratch.seen_obs), the unnormalised mass over next states, each state
  // once (scratch.per_obs).
  void Successors(const Belief& b, int a, Scratch& scratch) const;
  // max over alpha of sum_j mass_j alpha(state_j), where entry(j) returns
  // the pair (state_j, mass_j) for j < entries; *which (if not null) is set
  // to the first vector that attains it.
  template <typename Entry>
  double MaxDot(size_t entries, const Entry& entry, Scratch& scratch,
                size_t* which = nullptr) const;
  // Rebuilds by_state_ from alphas_; after every change of alphas_.
  void IndexByState();
  // Normalises scratch.mass over scratch.touched into out and clears both.
  bool Collect(Scratch& scratch, Belief* out) const;

  int32_t num_states_ = 0;
  int num_actions_ = 0;
  int num_observations_ = 0;
  double gamma_ = 0.0;
  std::vector<double> rewards_;  // expected reward of (i, a), at i * num_actions + a
  absl::flat_hash_map<State, int32_t> index_;
  std::vector<size_t> offsets_;  // num_states * num_actions + 1
  std::vector<Outcome> outcomes_;
  std::vector<double> alphas_;    // num_vectors x num_states, row-major
  std::vector<double> by_state_;  // the same, num_states x num_vectors
  double initial_value_ = 0.0;
  double blind_initial_value_ = 0.0;
  int64_t backups_ = 0;
  int64_t work_ = 0;
};

template <typename Entry>
inline double BeliefBound::MaxDot(size_t entries, const Entry& entry, Scratch& scratch,
                           size_t* which) const {
  // State-major rows, so that each entry adds one contiguous row to every
  // vector's sum: the loop the compiler turns into vector instructions.
  const size_t count = static_cast<size_t>(num_vectors());
  std::vector<double>& dots = scratch.dots;
  dots.assign(count, 0.0);
  double* __restrict sums = dots.data();
  for (size_t j = 0; j < entries; ++j) {
    const auto [state, mass] = entry(j);
    const double* __restrict row = by_state_.data() + static_cast<size_t>(state) * count;
    for (size_t k = 0; k < count; ++k) sums[k] += mass * row[k];
  }
  double best = -std::numeric_limits<double>::infinity();
  if (which == nullptr) {
    for (size_t k = 0; k < count; ++k) best = std::max(best, sums[k]);
    return best;
  }
  for (size_t k = 0; k < count; ++k) {
    if (sums[k] > best) {  // the first of equal values, as the builder always chose
      best = sums[k];
      *which = k;
    }
  }
  return best;
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_BELIEF_BOUND_H_
