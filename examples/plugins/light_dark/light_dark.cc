// Copyright 2026 The pomcpe Authors.
//
// Light Dark, in the one-dimensional form Sunberg & Kochenderfer planned in
// ("Online Algorithms for POMDPs with Continuous State, Action, and
// Observation Spaces", ICAPS 2018, section 6.1; SimpleLightDark in their
// experiments' repository), as a pomcpe domain plugin with vector
// observations, built against the installed SDK alone (pomcpe/plugin.h).
//
// The agent is at an integer position s in [-30, 30], uniformly at random at
// the start. Actions move it by -10, -1, +1 or +10 (clamped to the range;
// reward -1), or stop it: +100 when it stops at 0, -100 elsewhere, and the
// episode ends. After every step it observes its position with Gaussian
// noise whose standard deviation is |s' - 10| + 0.0001: exact in the light at
// 10, worse the further from it. So the agent that does well walks to the
// light first, learns where it is, then walks to the origin and stops: the
// textbook information-gathering problem. Discount 0.95. (The source also
// observes, after the stop, the terminal position 31 with deviation 21.0001;
// this model does the same, though no planner reads it.)
//
// State: the position + 30 (0 .. 60), 61 after the stop (terminal).
// Observation: one double, the noisy position.
//
// Rollouts: with rollout=fully_observed (the default) the rollout policy
// walks the shortest way to 0 and stops, knowing the state: its return from
// s is the value of the fully observed problem at s, the leaf value
// ("FOValue") the source's POMCPOW runs used. rollout=random: uniform.

#include <array>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "pomcpe/plugin.h"

namespace {

using pomcpe::State;

constexpr int kRadius = 30;
constexpr int kLight = 10;
constexpr int kPositions = 2 * kRadius + 1;  // states 0 .. 60
constexpr State kStopped = kPositions;       // 61
constexpr std::array<int, 5> kMoves = {-10, -1, 0, 1, 10};
constexpr int kStop = 2;  // the action whose move is 0
constexpr double kCorrect = 100.0, kIncorrect = -100.0, kStepCost = -1.0;
constexpr double kDiscount = 0.95;

int Position(State s) { return static_cast<int>(s) - kRadius; }
State StateAt(int position) { return static_cast<State>(position + kRadius); }

double Deviation(int position) { return std::abs(position - kLight) + 0.0001; }

class LightDark final : public pomcpe::Model {
 public:
  explicit LightDark(bool fully_observed_rollouts)
      : fully_observed_rollouts_(fully_observed_rollouts) {
    // The shortest walk to 0 from every position, by moves of 1 and 10:
    // value iteration on the fully observed problem, which with these
    // deterministic moves is a breadth-first search from 0.
    std::array<int, kPositions> steps;
    steps.fill(-1);
    steps[kRadius] = 0;
    for (bool changed = true; changed;) {
      changed = false;
      for (int p = -kRadius; p <= kRadius; ++p) {
        for (int a = 0; a < 5; ++a) {
          if (a == kStop) continue;
          const int q = Clamp(p + kMoves[a]);
          const int via = steps[q + kRadius];
          int& here = steps[p + kRadius];
          if (via >= 0 && (here < 0 || via + 1 < here)) {
            here = via + 1;
            best_[p + kRadius] = a;
            changed = true;
          }
        }
      }
    }
    best_[kRadius] = kStop;
  }

  std::string name() const override { return "light_dark"; }
  int num_actions() const override { return 5; }
  int num_observations() const override { return 0; }
  int observation_dimensions() const override { return 1; }
  int64_t num_states() const override { return kPositions + 1; }

  std::string ActionName(int a) const override {
    return a == kStop ? "stop" : absl::StrCat("move", kMoves[a] > 0 ? "+" : "", kMoves[a]);
  }
  std::string ObservationName(int /*o*/) const override { return "position"; }
  std::string StateToString(State s) const override {
    return s == kStopped ? "stopped" : absl::StrCat("at ", Position(s));
  }

  double discount() const override { return kDiscount; }
  double min_reward() const override { return kIncorrect; }
  double max_reward() const override { return kCorrect; }
  bool episodic() const override { return true; }

  State SampleInitialState(pomcpe::Rng& rng) const override {
    return static_cast<State>(rng.Uniform(kPositions));
  }

  pomcpe::StepResult Step(State s, int action, pomcpe::Rng& /*rng*/) const override {
    if (action == kStop) {
      const bool home = Position(s) == 0;
      return {kStopped, -1, home ? kCorrect : kIncorrect, true,
              home ? pomcpe::Outcome::kSuccess : pomcpe::Outcome::kFailure};
    }
    return {StateAt(Clamp(Position(s) + kMoves[action])), -1, kStepCost, false,
            pomcpe::Outcome::kNone};
  }

  pomcpe::StepResult StepObserving(State s, int action, pomcpe::Rng& rng,
                                   double* observation) const override {
    const pomcpe::StepResult r = Step(s, action, rng);
    const int at = ObservedPosition(r.next);
    observation[0] = at + Deviation(at) * rng.Normal();
    return r;
  }

  bool IsTerminal(State s) const override { return s == kStopped; }

  bool has_observation_probability() const override { return true; }
  double ObservationDensity(State next, int /*action*/,
                            const double* observation) const override {
    const int at = ObservedPosition(next);
    const double sigma = Deviation(at);
    const double z = (observation[0] - at) / sigma;
    return std::exp(-0.5 * z * z) / (sigma * 2.5066282746310002);  // sqrt(2 pi)
  }

  bool has_rollout_policy() const override { return fully_observed_rollouts_; }
  int RolloutAction(State s, uint64_t /*memory*/, pomcpe::Rng& /*rng*/) const override {
    return best_[s];
  }
  RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                        pomcpe::Rng& rng) const override {
    return pomcpe::RunRollout(*this, s, memory, max_steps, gamma, rng);
  }

 private:
  static int Clamp(int p) { return p < -kRadius ? -kRadius : (p > kRadius ? kRadius : p); }
  // The position the observation is centred on: the source's terminal
  // state is the position radius + 1.
  static int ObservedPosition(State s) { return s == kStopped ? kRadius + 1 : Position(s); }

  bool fully_observed_rollouts_;
  std::array<int, kPositions> best_{};  // the fully observed policy's action
};

void RegisterLightDark(pomcpe::DomainRegistrar& registrar) {
  registrar.Add({
      .name = "light_dark",
      .description =
          "Light Dark (Sunberg & Kochenderfer, ICAPS 2018): walk an integer line from an "
          "unknown start in [-30, 30] to 0 and stop there (+100, else -100; each move -1); "
          "the position is observed with Gaussian noise of deviation |s - 10| + 0.0001, "
          "so the way home goes by the light at 10. One continuous observation.",
      .parameters = {{"rollout", "fully_observed",
                      "fully_observed (walk home knowing the state: the fully observed "
                      "value, as the source's runs) or random"}},
      .factory = [](const pomcpe::DomainParams& params)
          -> absl::StatusOr<std::unique_ptr<pomcpe::Model>> {
        const std::string& rollout = params.at("rollout");
        if (rollout != "fully_observed" && rollout != "random") {
          return absl::InvalidArgumentError(absl::StrCat(
              "light_dark parameter rollout must be fully_observed or random, got '",
              rollout.substr(0, 64), "'"));
        }
        return std::make_unique<LightDark>(rollout == "fully_observed");
      },
  });
}

}  // namespace

POMCPE_DOMAIN_PLUGIN(RegisterLightDark)
