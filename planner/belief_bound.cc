// Copyright 2026 The pomcpe Authors.

#include "planner/belief_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pomcpe {

bool BeliefBound::Collect(Scratch& scratch, Belief* out) const {
  out->clear();
  double total = 0.0;
  for (int32_t s : scratch.touched) total += scratch.mass[s];
  const bool ok = total > 0;
  for (int32_t s : scratch.touched) {
    if (ok) {
      out->states.push_back(s);
      out->probabilities.push_back(scratch.mass[s] / total);
    }
    scratch.mass[s] = 0.0;
  }
  scratch.touched.clear();
  return ok;
}

bool BeliefBound::FromSamples(absl::Span<const State> samples, Scratch& scratch,
                              Belief* out) const {
  scratch.mass.resize(num_states_, 0.0);
  bool known = true;
  for (State s : samples) {
    const auto i = index_.find(s);
    if (i == index_.end()) {
      known = false;
      continue;
    }
    if (scratch.mass[i->second] == 0.0) scratch.touched.push_back(i->second);
    scratch.mass[i->second] += 1.0;
  }
  return Collect(scratch, out) && known;
}

bool BeliefBound::Update(const Belief& b, int action, int observation, Scratch& scratch,
                         Belief* out) const {
  scratch.mass.resize(num_states_, 0.0);
  for (size_t k = 0; k < b.states.size(); ++k) {
    for (const Outcome& o : Outcomes(b.states[k], action)) {
      if (o.observation != observation) continue;
      if (scratch.mass[o.next] == 0.0) scratch.touched.push_back(o.next);
      scratch.mass[o.next] += b.probabilities[k] * o.probability;
    }
  }
  return Collect(scratch, out);
}

void BeliefBound::Successors(const Belief& b, int a, Scratch& scratch) const {
  std::vector<std::vector<std::pair<int32_t, double>>>& per_obs_ = scratch.per_obs;
  std::vector<int32_t>& seen_obs_ = scratch.seen_obs;
  if (per_obs_.size() < static_cast<size_t>(num_observations_)) per_obs_.resize(num_observations_);
  for (int32_t o : seen_obs_) per_obs_[o].clear();
  seen_obs_.clear();
  for (size_t k = 0; k < b.states.size(); ++k) {
    for (const Outcome& out : Outcomes(b.states[k], a)) {
      std::vector<std::pair<int32_t, double>>& list = per_obs_[out.observation];
      if (list.empty()) seen_obs_.push_back(out.observation);
      list.emplace_back(out.next, b.probabilities[k] * out.probability);
    }
  }
  // Merge repeated next states, so each list is a sparse vector: the first
  // entry of a state takes the later ones' mass (scratch.slot holds its
  // position while its observation's list is merged, -1 otherwise).
  std::vector<int32_t>& slot = scratch.slot;
  if (slot.size() < static_cast<size_t>(num_states_)) slot.assign(num_states_, -1);
  for (int32_t o : seen_obs_) {
    std::vector<std::pair<int32_t, double>>& list = per_obs_[o];
    size_t w = 0;
    for (size_t r = 0; r < list.size(); ++r) {
      int32_t& at = slot[list[r].first];
      if (at >= 0) {
        list[at].second += list[r].second;
      } else {
        at = static_cast<int32_t>(w);
        list[w++] = list[r];
      }
    }
    list.resize(w);
    for (const auto& entry : list) slot[entry.first] = -1;
  }
}

double BeliefBound::Lookahead(const Belief& b, int action, Scratch& scratch) const {
  Successors(b, action, scratch);
  double value = 0.0;
  for (size_t k = 0; k < b.states.size(); ++k) {
    value += b.probabilities[k] * rewards_[static_cast<size_t>(b.states[k]) * num_actions_ + action];
  }
  // V is linear in the unnormalised belief: P(o) V(b^{a,o}) = max over
  // alpha of the mass's dot product with it.
  for (int32_t o : scratch.seen_obs) {
    const std::vector<std::pair<int32_t, double>>& mass = scratch.per_obs[o];
    value += gamma_ * MaxDot(mass.size(), [&](size_t j) { return mass[j]; }, scratch);
  }
  return value;
}

double BeliefBound::Value(const Belief& b, Scratch& scratch) const {
  return MaxDot(b.states.size(),
                [&](size_t j) { return std::make_pair(b.states[j], b.probabilities[j]); }, scratch);
}

double BeliefBound::Value(const Belief& b) const {
  Scratch scratch;
  return Value(b, scratch);
}

void BeliefBound::IndexByState() {
  const size_t n = static_cast<size_t>(num_states_);
  const size_t count = alphas_.size() / n;
  by_state_.resize(alphas_.size());
  for (size_t k = 0; k < count; ++k) {
    for (size_t i = 0; i < n; ++i) by_state_[i * count + k] = alphas_[k * n + i];
  }
}

}  // namespace pomcpe
