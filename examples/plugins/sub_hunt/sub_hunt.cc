// Copyright 2026 The pomcpe Authors.
//
// Sub Hunt (Sunberg & Kochenderfer, "Online Algorithms for POMDPs with
// Continuous State, Action, and Observation Spaces", ICAPS 2018, section
// 6.2; the package SubHunt.jl) as a pomcpe domain plugin with vector
// observations, built against the installed SDK alone (pomcpe/plugin.h).
//
// On a size x size grid (cells 1 .. size each way; 20 by default) our
// submarine starts in the middle, (size/2, size/2) rounded half to even,
// and hunts an enemy that crosses the grid from one edge to the opposite
// one (its goal, one of north, east, south, west, each with probability
// 1/4), starting at a uniformly random cell of the far edge. Each step the
// enemy moves, with probability 1/2, two cells toward its goal, else one
// toward it and one to its left or its right (1/4 each), clamped to the
// grid; once it reaches its goal edge the episode ends with nothing.
//
// Actions: north, east, south, west (our submarine moves 3 cells, clamped),
// ping (we stay; the enemy becomes aware of us, for good), engage (we stay
// and fire): when the enemy was within 2.0 of us before the step, it is
// sunk (+100, the episode ends), for certain if it was unaware and with
// probability 0.6 if aware (else it moves as above). Nothing else is
// rewarded. Discount 0.99.
//
// Observation: eight sonar beams, each a real reading. Beam b (1 .. 8)
// covers the bearings (45(b - 1), 45 b] degrees, counter-clockwise from east,
// of the enemy from us after the step (bearing 0 is beam 8). After a ping
// the enemy's beam reads Normal(distance, 0.5) and the others Normal(size,
// 0.5). Passively, an enemy within 3.0 shows in its beam as Normal(distance,
// 0.5); every other beam (all of them, when it is further) reads Normal(3.0,
// 5.0).
//
// State: own (x, y), enemy (x, y), goal, aware, in one index (0 .. 8 size^4
// - 1), and 8 size^4 for sunk (terminal, as is an enemy at its goal edge).
//
// Rollouts: with rollout=fully_observed (the default) the rollout policy is
// the optimal policy of the fully observed problem, solved exactly when the
// model first rolls out (one backward pass over the states):
// a rollout's return is then a sample of the fully observed value, the
// leaf value ("FOValue") of the source's runs. rollout=random: uniform.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "pomcpe/plugin.h"

namespace {

using pomcpe::State;

enum Action { kNorth = 0, kEast, kSouth, kWest, kPing, kEngage };
constexpr std::array<int, 4> kDx = {0, 1, 0, -1};
constexpr std::array<int, 4> kDy = {1, 0, -1, 0};
constexpr int kOwnSpeed = 3;
constexpr double kKillRadius = 2.0;
constexpr double kAwareKill = 0.6;
constexpr double kPassiveRadius = 3.0;
constexpr double kPassiveStd = 5.0;
constexpr double kDetectedStd = 0.5;
constexpr double kActiveStd = 0.5;
constexpr double kDiscount = 0.99;
constexpr double kSunkReward = 100.0;
constexpr int kBeams = 8;

struct Sub {
  int ox, oy, tx, ty, goal;
  bool aware;
};

int Left(int goal) { return (goal + 3) % 4; }   // north's left is west
int Right(int goal) { return (goal + 1) % 4; }  // north's right is east

double NormalDensity(double x, double mean, double sd) {
  const double z = (x - mean) / sd;
  return std::exp(-0.5 * z * z) / (sd * 2.5066282746310002);
}

// The beam (0 .. 7 for the source's 1 .. 8) the offset (dx, dy) lies in.
int BeamOf(int dx, int dy) {
  double angle = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
  while (angle <= 0.0) angle += 2 * M_PI;
  const int beam = static_cast<int>(std::ceil(8 * angle / (2 * M_PI)));
  return std::clamp(beam, 1, 8) - 1;
}

class SubHunt final : public pomcpe::Model {
 public:
  SubHunt(int size, bool fully_observed_rollouts)
      : size_(size),
        sunk_(static_cast<State>(8) * size * size * size * size),
        fully_observed_rollouts_(fully_observed_rollouts) {}

  std::string name() const override { return "sub_hunt"; }
  int num_actions() const override { return 6; }
  int num_observations() const override { return 0; }
  int observation_dimensions() const override { return kBeams; }
  int64_t num_states() const override { return static_cast<int64_t>(sunk_) + 1; }

  std::string ActionName(int a) const override {
    static constexpr const char* kNames[] = {"north", "east", "south", "west", "ping", "engage"};
    return kNames[a];
  }
  std::string ObservationName(int /*o*/) const override { return "sonar"; }
  std::string StateToString(State s) const override {
    if (s == sunk_) return "sunk";
    static constexpr const char* kGoals[] = {"north", "east", "south", "west"};
    const Sub x = Decode(s);
    return absl::StrCat("own (", x.ox, ",", x.oy, "), enemy (", x.tx, ",", x.ty, ") heading ",
                        kGoals[x.goal], x.aware ? ", aware" : "");
  }

  double discount() const override { return kDiscount; }
  double min_reward() const override { return 0.0; }
  double max_reward() const override { return kSunkReward; }
  bool episodic() const override { return true; }

  State SampleInitialState(pomcpe::Rng& rng) const override {
    const int mid = static_cast<int>(std::nearbyint(size_ / 2.0));  // half to even
    const int goal = static_cast<int>(rng.Uniform(4));
    const int start = 1 + static_cast<int>(rng.Uniform(static_cast<uint32_t>(size_)));
    Sub s{mid, mid, 0, 0, goal, false};
    if (kDx[goal] == 0) {  // north or south: from the far row
      s.tx = start;
      s.ty = kDy[goal] > 0 ? 1 : size_;
    } else {
      s.tx = kDx[goal] > 0 ? 1 : size_;
      s.ty = start;
    }
    return Encode(s);
  }

  pomcpe::StepResult Step(State state, int action, pomcpe::Rng& rng) const override {
    const Sub s = Decode(state);
    if (action == kEngage && InRange(s) && (!s.aware || rng.Bernoulli(kAwareKill))) {
      return {sunk_, -1, kSunkReward, true, pomcpe::Outcome::kSuccess};
    }
    const double u = rng.UniformDouble();
    const Sub next = EnemyMoved(OwnMoved(s, action), s, u < 0.5 ? 0 : (u < 0.75 ? 1 : 2));
    const bool escaped = AtGoal(next);
    return {Encode(next), -1, 0.0, escaped,
            escaped ? pomcpe::Outcome::kFailure : pomcpe::Outcome::kNone};
  }

  pomcpe::StepResult StepObserving(State s, int action, pomcpe::Rng& rng,
                                   double* observation) const override {
    const pomcpe::StepResult r = Step(s, action, rng);
    const Sonar sonar = SonarAfter(r.next, action);
    for (int b = 0; b < kBeams; ++b) {
      observation[b] = b == sonar.beam ? sonar.beam_mean + sonar.beam_sd * rng.Normal()
                                       : sonar.other_mean + sonar.other_sd * rng.Normal();
    }
    return r;
  }

  bool IsTerminal(State s) const override { return s == sunk_ || AtGoal(Decode(s)); }
  bool IsValidState(State s) const override { return s <= sunk_; }

  bool has_observation_probability() const override { return true; }
  double ObservationDensity(State next, int action, const double* observation) const override {
    const Sonar sonar = SonarAfter(next, action);
    double p = 1.0;
    for (int b = 0; b < kBeams; ++b) {
      p *= b == sonar.beam ? NormalDensity(observation[b], sonar.beam_mean, sonar.beam_sd)
                           : NormalDensity(observation[b], sonar.other_mean, sonar.other_sd);
    }
    return p;
  }

  bool has_rollout_policy() const override { return fully_observed_rollouts_; }
  int RolloutAction(State s, uint64_t /*memory*/, pomcpe::Rng& /*rng*/) const override {
    std::call_once(policy_once_, [this] { SolveFullyObserved(); });
    return policy_[s];
  }
  RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                        pomcpe::Rng& rng) const override {
    return pomcpe::RunRollout(*this, s, memory, max_steps, gamma, rng);
  }

 private:
  struct Sonar {
    int beam;  // the beam that sees the enemy, or -1
    double beam_mean, beam_sd, other_mean, other_sd;
  };

  Sonar SonarAfter(State next, int action) const {
    // Sunk: the source's terminal state puts both at (-1, -1): distance 0,
    // bearing 0.
    int dx = 0, dy = 0;
    if (next != sunk_) {
      const Sub s = Decode(next);
      dx = s.tx - s.ox;
      dy = s.ty - s.oy;
    }
    const double distance = std::sqrt(static_cast<double>(dx * dx + dy * dy));
    if (action == kPing) return {BeamOf(dx, dy), distance, kActiveStd, double(size_), kActiveStd};
    if (distance <= kPassiveRadius) {
      return {BeamOf(dx, dy), distance, kDetectedStd, kPassiveRadius, kPassiveStd};
    }
    return {-1, 0, 1, kPassiveRadius, kPassiveStd};
  }

  // `s` after our part of `action`: a move of kOwnSpeed cells, or a ping
  // that makes the enemy aware (an engagement moves no one).
  Sub OwnMoved(const Sub& s, int action) const {
    Sub next = s;
    if (action < 4) {
      next.ox = Clamp(s.ox + kOwnSpeed * kDx[action]);
      next.oy = Clamp(s.oy + kOwnSpeed * kDy[action]);
    } else if (action == kPing) {
      next.aware = true;
    }
    return next;
  }
  // `next` with the enemy moved from its cell in `s`: way 0 (probability
  // 1/2) two cells toward its goal, way 1 (1/4) one toward it and one to its
  // left, way 2 (1/4) one toward it and one to its right; clamped.
  Sub EnemyMoved(Sub next, const Sub& s, int way) const {
    const int g = s.goal;
    if (way == 0) {
      next.tx = Clamp(s.tx + 2 * kDx[g]);
      next.ty = Clamp(s.ty + 2 * kDy[g]);
    } else {
      const int side = way == 1 ? Left(g) : Right(g);
      next.tx = Clamp(s.tx + kDx[g] + kDx[side]);
      next.ty = Clamp(s.ty + kDy[g] + kDy[side]);
    }
    return next;
  }

  bool InRange(const Sub& s) const {
    const double dx = s.tx - s.ox, dy = s.ty - s.oy;
    return std::sqrt(dx * dx + dy * dy) <= kKillRadius;
  }
  bool AtGoal(const Sub& s) const {
    switch (s.goal) {
      case kNorth: return s.ty == size_;
      case kEast: return s.tx == size_;
      case kSouth: return s.ty == 1;
      default: return s.tx == 1;
    }
  }
  int Clamp(int v) const { return std::clamp(v, 1, size_); }

  State Encode(const Sub& s) const {
    const State n = static_cast<State>(size_);
    State i = static_cast<State>(s.ox - 1);
    i = i * n + static_cast<State>(s.oy - 1);
    i = i * n + static_cast<State>(s.tx - 1);
    i = i * n + static_cast<State>(s.ty - 1);
    i = i * 4 + static_cast<State>(s.goal);
    return i * 2 + (s.aware ? 1 : 0);
  }
  Sub Decode(State i) const {
    const State n = static_cast<State>(size_);
    Sub s;
    s.aware = (i & 1) != 0;
    i >>= 1;
    s.goal = static_cast<int>(i % 4);
    i /= 4;
    s.ty = static_cast<int>(i % n) + 1;
    i /= n;
    s.tx = static_cast<int>(i % n) + 1;
    i /= n;
    s.oy = static_cast<int>(i % n) + 1;
    i /= n;
    s.ox = static_cast<int>(i) + 1;
    return s;
  }

  // The fully observed problem solved exactly in one backward pass: every
  // step the enemy survives takes it at least one row nearer its goal edge,
  // so the values of the states one row nearer are final before a row's
  // are computed (value iteration in that order converges in one sweep).
  void SolveFullyObserved() const {
    const size_t n = static_cast<size_t>(sunk_) + 1;
    value_.assign(n, 0.0);
    policy_.assign(n, 0);
    for (int goal = 0; goal < 4; ++goal) {
      for (int progress = size_ - 1; progress >= 1; --progress) {
        for (int across = 1; across <= size_; ++across) {
          Sub x{0, 0, 0, 0, goal, false};
          // The enemy's cell at this progress toward `goal`.
          const int along = kDx[goal] + kDy[goal] > 0 ? progress : size_ + 1 - progress;
          if (kDx[goal] == 0) {
            x.tx = across;
            x.ty = along;
          } else {
            x.tx = along;
            x.ty = across;
          }
          for (x.ox = 1; x.ox <= size_; ++x.ox) {
            for (x.oy = 1; x.oy <= size_; ++x.oy) {
              for (int aware = 0; aware < 2; ++aware) {
                x.aware = aware != 0;
                double best = -1;
                int best_action = 0;
                for (int a = 0; a < 6; ++a) {
                  const double q = Backup(x, a);
                  if (q > best) {
                    best = q;
                    best_action = a;
                  }
                }
                const State s = Encode(x);
                value_[s] = best;
                policy_[s] = static_cast<uint8_t>(best_action);
              }
            }
          }
        }
      }
    }
  }

  // sum over the outcomes of (s, a) of p (r + gamma V(next)).
  double Backup(const Sub& s, int a) const {
    double kill = 0;
    if (a == kEngage && InRange(s)) kill = s.aware ? kAwareKill : 1.0;
    const Sub next = OwnMoved(s, a);
    static constexpr double kWay[3] = {0.5, 0.25, 0.25};
    double moved = 0;
    for (int way = 0; way < 3; ++way) {
      const Sub t = EnemyMoved(next, s, way);
      moved += kWay[way] * (AtGoal(t) ? 0.0 : value_[Encode(t)]);
    }
    return kill * kSunkReward + (1 - kill) * kDiscount * moved;
  }

  int size_;
  State sunk_;
  bool fully_observed_rollouts_;
  // The fully observed solution, made at the first rollout (mutable: the
  // model is immutable to its callers; std::call_once makes the one write
  // safe among search threads).
  mutable std::once_flag policy_once_;
  mutable std::vector<double> value_;
  mutable std::vector<uint8_t> policy_;
};

void RegisterSubHunt(pomcpe::DomainRegistrar& registrar) {
  registrar.Add({
      .name = "sub_hunt",
      .description =
          "Sub Hunt (Sunberg & Kochenderfer, ICAPS 2018): sink an enemy submarine crossing "
          "a grid toward an unknown edge, with eight noisy sonar beams (a ping reads its "
          "distance and bearing but makes it aware, and harder to sink). Eight continuous "
          "readings per observation.",
      .parameters = {{"size", "20", "the grid's side, an integer in [6, 40]"},
                     {"rollout", "fully_observed",
                      "fully_observed (the fully observed problem's optimal policy, solved "
                      "at the first rollout: the source's leaf value) or random"}},
      .factory = [](const pomcpe::DomainParams& params)
          -> absl::StatusOr<std::unique_ptr<pomcpe::Model>> {
        int size = 0;
        if (!absl::SimpleAtoi(params.at("size"), &size) || size < 6 || size > 40) {
          return absl::InvalidArgumentError(absl::StrCat(
              "sub_hunt parameter size must be an integer in [6, 40], got '",
              params.at("size").substr(0, 64), "'"));
        }
        const std::string& rollout = params.at("rollout");
        if (rollout != "fully_observed" && rollout != "random") {
          return absl::InvalidArgumentError(absl::StrCat(
              "sub_hunt parameter rollout must be fully_observed or random, got '",
              rollout.substr(0, 64), "'"));
        }
        return std::make_unique<SubHunt>(size, rollout == "fully_observed");
      },
  });
}

}  // namespace

POMCPE_DOMAIN_PLUGIN(RegisterSubHunt)
