// Copyright 2026 The pomcpe Authors.

#include "domains/rocksample.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "absl/strings/str_cat.h"

namespace pomcpe {
namespace {

constexpr double kHalfEfficiencyDistance = 20.0;

// Rollout memory layout: bits 0-3 rover x, 4-7 rover y, then per rock i
// three bits at 8 + 3 i: the good-minus-bad reading count + 3 (0..6), or 7
// once the rock was sampled (its readings no longer matter). 8 + 3 * 15 bits
// fit in 64.
constexpr uint64_t kSampledCode = 7;
uint64_t MemCode(uint64_t m, int rock) { return (m >> (8 + 3 * rock)) & 7; }
int MemX(uint64_t m) { return static_cast<int>(m & 15); }
int MemY(uint64_t m) { return static_cast<int>((m >> 4) & 15); }
bool MemSampled(uint64_t m, int rock) { return MemCode(m, rock) == kSampledCode; }
int MemCount(uint64_t m, int rock) { return static_cast<int>(MemCode(m, rock)) - 3; }
uint64_t SetPosition(uint64_t m, int x, int y) {
  return (m & ~uint64_t{0xff}) | static_cast<uint64_t>(x) |
         (static_cast<uint64_t>(y) << 4);
}
uint64_t SetCode(uint64_t m, int rock, uint64_t code) {
  const int shift = 8 + 3 * rock;
  return (m & ~(uint64_t{7} << shift)) | (code << shift);
}
uint64_t SetCount(uint64_t m, int rock, int count) {
  return SetCode(m, rock, static_cast<uint64_t>(count + 3));
}

}  // namespace

absl::StatusOr<RockSample> RockSample::Create(int n, int k, bool preferred_rollouts) {
  if (n < 1 || n > kMaxSize) {
    return absl::InvalidArgumentError(
        absl::StrCat("rocksample: n must be in [1, ", kMaxSize, "], got ", n));
  }
  if (k < 1 || k > kMaxRocks || k > n * n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "rocksample: k must be in [1, min(", kMaxRocks, ", n*n)], got ", k));
  }
  auto made = [preferred_rollouts](RockSample model) {
    model.preferred_rollouts_ = preferred_rollouts;
    return model;
  };
  if (n == 7 && k == 8) {
    return made(RockSample(7, {{2, 0}, {0, 1}, {3, 1}, {6, 3}, {2, 4}, {3, 4}, {5, 5}, {1, 6}},
                      {0, 3}));
  }
  if (n == 11 && k == 11) {
    return made(RockSample(11,
                      {{0, 3}, {0, 7}, {1, 8}, {2, 4}, {3, 3}, {3, 8}, {4, 3},
                       {5, 8}, {6, 1}, {9, 3}, {9, 9}},
                      {0, 5}));
  }
  if (n == 15 && k == 15) {
    return made(RockSample(15,
                      {{0, 4}, {0, 11}, {1, 8}, {2, 4}, {2, 12}, {3, 9}, {4, 3}, {5, 14},
                       {6, 0}, {6, 8}, {9, 3}, {10, 2}, {11, 7}, {12, 12}, {14, 9}},
                      {0, 7}));
  }
  // Other sizes: distinct cells from a fixed seed, so an (n, k) instance is
  // the same everywhere.
  Rng rng(DeriveSeed(static_cast<uint64_t>(n) * 100 + k, 0x524f434bULL));
  std::vector<Cell> rocks;
  while (static_cast<int>(rocks.size()) < k) {
    Cell c{static_cast<int>(rng.Uniform(n)), static_cast<int>(rng.Uniform(n))};
    bool taken = false;
    for (const Cell& r : rocks) taken |= (r.x == c.x && r.y == c.y);
    if (!taken) rocks.push_back(c);
  }
  return made(RockSample(n, std::move(rocks), {0, n / 2}));
}

RockSample::RockSample(int n, std::vector<Cell> rocks, Cell start)
    : n_(n), k_(static_cast<int>(rocks.size())), rocks_(std::move(rocks)), start_(start) {
  grid_.assign(n_ * n_, -1);
  for (int i = 0; i < k_; ++i) grid_[rocks_[i].y * n_ + rocks_[i].x] = i;
  accuracy_.resize(static_cast<size_t>(n_) * n_ * k_);
  for (int y = 0; y < n_; ++y) {
    for (int x = 0; x < n_; ++x) {
      for (int i = 0; i < k_; ++i) {
        const double d = std::hypot(x - rocks_[i].x, y - rocks_[i].y);
        accuracy_[(y * n_ + x) * k_ + i] =
            (1.0 + std::pow(2.0, -d / kHalfEfficiencyDistance)) / 2.0;
      }
    }
  }
}

std::string RockSample::ActionName(int a) const {
  static constexpr const char* kMoves[5] = {"north", "east", "south", "west", "sample"};
  if (a < kCheckFirst) return kMoves[a];
  return absl::StrCat("check_", a - kCheckFirst);
}

std::string RockSample::ObservationName(int o) const {
  static constexpr const char* kNames[3] = {"none", "good", "bad"};
  return kNames[o];
}

std::string RockSample::StateToString(State s) const {
  if (IsTerminal(s)) return "exited";
  std::string rocks;
  for (int i = 0; i < k_; ++i) rocks.push_back((GoodMask(s) >> i) & 1 ? 'G' : 'b');
  return absl::StrCat("(", X(s), ",", Y(s), ") rocks=", rocks);
}

State RockSample::SampleInitialState(Rng& rng) const {
  const uint32_t mask = static_cast<uint32_t>(rng.Next()) & ((1u << k_) - 1);
  return MakeState(start_.x, start_.y, mask);
}

StepResult RockSample::Step(State s, int action, Rng& rng) const {
  const int x = X(s), y = Y(s);
  uint32_t good = GoodMask(s);
  if (action >= kCheckFirst) {
    const int rock = action - kCheckFirst;
    const bool is_good = (good >> rock) & 1;
    const bool truthful = rng.Bernoulli(CheckAccuracy(x, y, rock));
    return {s, (is_good == truthful) ? kGood : kBad, 0.0, false, Outcome::kNone};
  }
  // Moves and sampling by table and selects rather than a switch: random
  // rollouts pick the action uniformly, so a jump on it is mispredicted on
  // most steps. North stops at n - 1, south and west at 0; east may reach
  // x = n, the exit.
  static constexpr int kDx[kCheckFirst] = {0, 1, 0, -1, 0};
  static constexpr int kDy[kCheckFirst] = {1, 0, -1, 0, 0};
  const int nx = std::max(x + kDx[action], 0);
  const int ny = std::clamp(y + kDy[action], 0, n_ - 1);
  const int rock = action == kSample ? RockAt(x, y) : -1;
  const uint32_t sampled = rock >= 0 ? 1u << rock : 0u;
  const bool exited = nx == n_;
  double reward = exited ? 10.0 : 0.0;
  if (sampled != 0) reward = (good & sampled) != 0 ? 10.0 : -10.0;
  good &= ~sampled;
  return {MakeState(nx, ny, good), kNone, reward, exited,
          exited ? Outcome::kSuccess : Outcome::kNone};
}

std::vector<State> RockSample::States() const {
  std::vector<State> states;
  const uint32_t masks = 1u << k_;
  for (uint32_t mask = 0; mask < masks; ++mask) {
    for (int y = 0; y < n_; ++y) {
      for (int x = 0; x <= n_; ++x) states.push_back(MakeState(x, y, mask));  // x == n: exited
    }
  }
  return states;
}

std::vector<std::pair<State, double>> RockSample::InitialDistribution() const {
  std::vector<std::pair<State, double>> out;
  const uint32_t masks = 1u << k_;
  for (uint32_t mask = 0; mask < masks; ++mask) {
    out.emplace_back(MakeState(start_.x, start_.y, mask), 1.0 / masks);
  }
  return out;
}

std::vector<Transition> RockSample::Transitions(State s, int action) const {
  if (action < kCheckFirst) {  // moves and sampling are deterministic
    Rng unused(0);
    const StepResult r = Step(s, action, unused);
    return {{r.next, r.observation, r.reward, 1.0}};
  }
  const int rock = action - kCheckFirst;
  const double accuracy = CheckAccuracy(X(s), Y(s), rock);
  const bool is_good = (GoodMask(s) >> rock) & 1;
  const double p_good = is_good ? accuracy : 1 - accuracy;
  std::vector<Transition> out;
  if (p_good > 0) out.push_back({s, kGood, 0.0, p_good});
  if (p_good < 1) out.push_back({s, kBad, 0.0, 1 - p_good});
  return out;
}

uint64_t RockSample::InitialMemory() const {
  uint64_t m = SetPosition(0, start_.x, start_.y);
  for (int i = 0; i < k_; ++i) m = SetCount(m, i, 0);
  return m;
}

uint64_t RockSample::UpdateMemory(uint64_t m, int action, int observation) const {
  int x = MemX(m), y = MemY(m);
  switch (action) {
    case kNorth:
      if (y + 1 < n_) ++y;
      return SetPosition(m, x, y);
    case kSouth:
      if (y > 0) --y;
      return SetPosition(m, x, y);
    case kWest:
      if (x > 0) --x;
      return SetPosition(m, x, y);
    case kEast:
      return x + 1 < n_ ? SetPosition(m, x + 1, y) : m;
    case kSample: {
      const int rock = RockAt(x, y);
      if (rock < 0) return m;
      return SetCode(m, rock, kSampledCode);
    }
    default: {
      const int rock = action - kCheckFirst;
      if (MemSampled(m, rock)) return m;
      int count = MemCount(m, rock) + (observation == kGood ? 1 : -1);
      if (count > 3) count = 3;
      if (count < -3) count = -3;
      return SetCount(m, rock, count);
    }
  }
}

int RockSample::RolloutAction(State s, uint64_t m, Rng& rng) const {
  const int x = X(s), y = Y(s);
  const int here = RockAt(x, y);
  if (here >= 0 && !MemSampled(m, here) && MemCount(m, here) > 0) return kSample;

  bool all_bad = true, north = false, south = false, west = false;
  for (int i = 0; i < k_; ++i) {
    if (MemSampled(m, i) || MemCount(m, i) < 0) continue;
    all_bad = false;
    north |= rocks_[i].y > y;
    south |= rocks_[i].y < y;
    west |= rocks_[i].x < x;
  }
  if (all_bad) return kEast;

  int candidates[5 + kMaxRocks];
  int n = 0;
  if (north && y + 1 < n_) candidates[n++] = kNorth;
  candidates[n++] = kEast;
  if (south && y > 0) candidates[n++] = kSouth;
  if (west && x > 0) candidates[n++] = kWest;
  for (int i = 0; i < k_; ++i) {
    if (!MemSampled(m, i) && std::abs(MemCount(m, i)) < 2) {
      candidates[n++] = kCheckFirst + i;
    }
  }
  return candidates[rng.Uniform(n)];
}

[[gnu::flatten]] Model::RolloutReturn RockSample::Rollout(State s, uint64_t memory, int max_steps, double gamma,
                               Rng& rng) const {
  return RunRollout(*this, s, memory, max_steps, gamma, rng);
}

}  // namespace pomcpe
