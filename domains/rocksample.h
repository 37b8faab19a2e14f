// Copyright 2026 The pomcpe Authors.
//
// RockSample(n, k) (Smith & Simmons, "Heuristic Search Value Iteration for
// POMDPs", UAI 2004). A rover on an n x n grid knows where k rocks lie but
// not which are good. Sampling the rock under it pays +10 if the rock is good
// (the rock then turns bad) and -10 if it is bad; checking rock i returns
// "good" or "bad", correct with probability (1 + 2^(-d / d0)) / 2 at
// Euclidean distance d, d0 = 20; moving east off the grid exits with +10 and
// ends the episode. gamma = 0.95. Moving into another edge and sampling an
// empty cell change nothing and cost nothing.
//
// Rock layouts and start cells for (7, 8), (11, 11) and (15, 15) are those
// of the published benchmarks (RockSample_7_8.pomdpx / RockSample_11_11, as
// used by Silver & Veness's POMCP code, rocksample.cpp Init_7_8 /
// Init_11_11 / Init_15_15, the layout of their NIPS 2010 Table 1); other
// (n, k) place rocks pseudo-randomly from a fixed seed and start at
// (0, n / 2).
//
// Actions: 0 north, 1 east, 2 south, 3 west, 4 sample, 5 + i check rock i.
// Observations: 0 none, 1 good, 2 bad.
// State bits: x (4), y (4), then one "good" bit per rock; x == n means exited.
//
// Rollout knowledge: Silver & Veness's "preferred actions" (sample a rock
// whose checks said good more often than bad, move only towards rocks not
// known to be bad, check only rocks still in doubt, head east when nothing is
// left), computed from a per-rock digest of the history: the number of good
// minus bad readings (saturating at +-3) and whether it was sampled, plus the
// rover's cell, which the action history determines.

#ifndef POMCPE_DOMAINS_ROCKSAMPLE_H_
#define POMCPE_DOMAINS_ROCKSAMPLE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "pomcpe/model.h"

namespace pomcpe {

class RockSample final : public Model {
 public:
  enum Action { kNorth = 0, kEast, kSouth, kWest, kSample, kCheckFirst };
  enum Observation { kNone = 0, kGood, kBad };
  static constexpr int kMaxSize = 15;
  // The rollout memory holds the rover's cell (8 bits) and 3 bits per rock.
  static constexpr int kMaxRocks = 15;

  // 1 <= n <= kMaxSize, 1 <= k <= min(kMaxRocks, n * n). With
  // `preferred_rollouts` false the model offers no rollout policy, so the
  // planner rolls out uniformly at random (the setting of Silver & Veness's
  // speed comparisons).
  static absl::StatusOr<RockSample> Create(int n, int k, bool preferred_rollouts = true);

  std::string name() const override { return "rocksample"; }
  int num_actions() const override { return kCheckFirst + k_; }
  int num_observations() const override { return 3; }
  int64_t num_states() const override {
    return (static_cast<int64_t>(n_) * n_ + n_) << k_;  // exit cells (n, y) too
  }
  std::string ActionName(int a) const override;
  std::string ObservationName(int o) const override;
  std::string StateToString(State s) const override;
  double discount() const override { return 0.95; }
  double min_reward() const override { return -10; }
  double max_reward() const override { return 10; }
  bool episodic() const override { return true; }
  State SampleInitialState(Rng& rng) const override;
  StepResult Step(State s, int action, Rng& rng) const override;
  // Step bound statically (Model::Rollout).
  RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                        Rng& rng) const override;
  bool IsTerminal(State s) const override { return X(s) >= n_; }
  // The encoding is sparse (4 bits per coordinate), not 0 .. num_states() - 1.
  bool IsValidState(State s) const override {
    return X(s) <= n_ && Y(s) < n_ && (s >> 8) < (State{1} << k_);
  }

  bool enumerable() const override { return true; }
  std::vector<State> States() const override;
  std::vector<std::pair<State, double>> InitialDistribution() const override;
  std::vector<Transition> Transitions(State s, int action) const override;

  bool has_rollout_policy() const override { return preferred_rollouts_; }
  uint64_t InitialMemory() const override;
  uint64_t UpdateMemory(uint64_t memory, int action, int observation) const override;
  int RolloutAction(State s, uint64_t memory, Rng& rng) const override;

  int size() const { return n_; }
  struct Cell {
    int x, y;
  };
  const std::vector<Cell>& rocks() const { return rocks_; }
  Cell start() const { return start_; }

  static State MakeState(int x, int y, uint32_t good_mask) {
    return static_cast<State>(x) | (static_cast<State>(y) << 4) |
           (static_cast<State>(good_mask) << 8);
  }
  static int X(State s) { return static_cast<int>(s & 15); }
  static int Y(State s) { return static_cast<int>((s >> 4) & 15); }
  static uint32_t GoodMask(State s) { return static_cast<uint32_t>(s >> 8); }
  // Probability that checking `rock` from (x, y) reports the truth.
  double CheckAccuracy(int x, int y, int rock) const {
    return accuracy_[(y * n_ + x) * k_ + rock];
  }

 private:
  RockSample(int n, std::vector<Cell> rocks, Cell start);
  int RockAt(int x, int y) const { return grid_[y * n_ + x]; }

  int n_, k_;
  bool preferred_rollouts_ = true;
  std::vector<Cell> rocks_;
  Cell start_;
  std::vector<int> grid_;         // rock index per cell, or -1
  std::vector<double> accuracy_;  // per (cell, rock)
};

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_ROCKSAMPLE_H_
