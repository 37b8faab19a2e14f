// Copyright 2026 The pomcpe Authors.
//
// The belief at a widened observation node (planner/planner.h, observation
// widening): the next states of the simulations that went through the node,
// each weighted by the likelihood of the node's observation given it,
// Z(o | s, a, s'), as POMCPOW keeps them (Sunberg & Kochenderfer, "Online
// Algorithms for POMDPs with Continuous State, Action, and Observation
// Spaces", ICAPS 2018, Algorithm 3). A simulation that goes on from the
// node draws its state, with the reward that led there, in proportion to
// the weights: the weighted set is an importance sample of the belief
// after the node's history, whatever observations the simulations that
// added to it drew themselves.
//
// The weights are kept as a running sum, so a draw is one binary search.
// Internal to the planner. Not thread-safe.

#ifndef POMCPE_PLANNER_WEIGHTED_BELIEF_H_
#define POMCPE_PLANNER_WEIGHTED_BELIEF_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pomcpe/model.h"
#include "pomcpe/random.h"

namespace pomcpe {

class WeightedBelief {
 public:
  struct Particle {
    State state;
    double reward;       // of the step that produced `state`
    double cumulative;   // the weights of this particle and every earlier one
    bool terminal;       // `state` is terminal
  };

  // Adds a particle of weight `weight` (>= 0; a NaN or negative one counts
  // as 0).
  void Add(State state, double reward, bool terminal, double weight) {
    const double w = weight > 0 ? weight : 0.0;
    particles_.push_back(Particle{state, reward, total_weight() + w, terminal});
    sum_squares_ += w * w;
  }

  // A particle drawn with probability weight / total_weight(), or uniformly
  // when every weight is 0 (no particle explains the observation better
  // than another). The belief must not be empty.
  const Particle& Sample(Rng& rng) const {
    const double total = total_weight();
    if (!(total > 0)) return particles_[rng.Uniform(static_cast<uint32_t>(particles_.size()))];
    const double point = rng.UniformDouble() * total;
    auto it = std::upper_bound(particles_.begin(), particles_.end(), point,
                               [](double p, const Particle& x) { return p < x.cumulative; });
    if (it == particles_.end()) --it;  // rounding: the point is the total
    return *it;
  }

  int64_t size() const { return static_cast<int64_t>(particles_.size()); }
  // Kish's effective sample size (sum w)^2 / sum w^2: how many unweighted
  // particles the weighted set is worth; 0 when every weight is 0.
  double effective_size() const {
    const double total = total_weight();
    return sum_squares_ > 0 ? total * total / sum_squares_ : 0.0;
  }
  bool empty() const { return particles_.empty(); }
  double total_weight() const { return particles_.empty() ? 0.0 : particles_.back().cumulative; }
  const std::vector<Particle>& particles() const { return particles_; }
  size_t heap_bytes() const { return particles_.capacity() * sizeof(Particle); }

 private:
  std::vector<Particle> particles_;
  double sum_squares_ = 0;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_WEIGHTED_BELIEF_H_
