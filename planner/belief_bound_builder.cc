// Copyright 2026 The pomcpe Authors.
//
// BeliefBound::Build: the offline construction of the bound (the tables,
// the blind vectors, the reachable beliefs and Perseus's backups;
// planner/belief_bound.h says what each is). The queries the search makes
// per simulation are in belief_bound.cc.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "planner/belief_bound.h"

namespace pomcpe {

// The construction's working state: expected rewards, the belief set and
// the backups. Only Build sees it.
class BeliefBound::Builder {
 public:
  Builder(BeliefBound& bound, double gamma, const std::function<absl::Status()>& interrupted)
      : bound_(bound), gamma_(gamma), interrupted_(interrupted) {}

  // Asks `interrupted` every 10^7 multiply-adds; once it says stop, every
  // loop ends and Build returns its status.
  bool Stopped() {
    if (!stop_.ok()) return true;
    if (interrupted_ && bound_.work_ >= next_check_) {
      next_check_ = bound_.work_ + 10'000'000;
      stop_ = interrupted_();
    }
    return !stop_.ok();
  }
  const absl::Status& stop() const { return stop_; }

  absl::Status Tables(const Model& model, const Limits& limits);
  void BlindVectors();
  void ReachableBeliefs(const Belief& start, int max_beliefs);
  void Perseus(int64_t max_work);

 private:
  int32_t n() const { return bound_.num_states_; }
  int actions() const { return bound_.num_actions_; }
  double Dot(const double* alpha, const Belief& b) const {
    double v = 0.0;
    for (size_t k = 0; k < b.states.size(); ++k) v += alpha[b.states[k]] * b.probabilities[k];
    return v;
  }
  const double* Alpha(const std::vector<double>& set, size_t k) const {
    return set.data() + k * static_cast<size_t>(n());
  }
  size_t Count(const std::vector<double>& set) const { return set.size() / n(); }
  // The best value over the current vectors at b, and which vector gives it.
  double Best(const Belief& b, size_t* which);
  void Successors(const Belief& b, int a) { bound_.Successors(b, a, scratch_); }
  // The successor for observation o after Successors(), normalised, without
  // terminal states, its states in increasing order (beliefs are told apart
  // by their lists); false if it is empty.
  bool Successor(int32_t o, Belief* out);
  // The fully observed MDP's optimal values after `sweeps` of value iteration.
  std::vector<double> MdpValues(int sweeps) const;
  // One point-based backup at b over alphas: appends the new vector to out.
  void Backup(const Belief& b, std::vector<double>* out);

  BeliefBound& bound_;
  const double gamma_;
  const std::function<absl::Status()>& interrupted_;
  absl::Status stop_;
  int64_t next_check_ = 0;
  std::vector<char> terminal_;
  double reward_range_ = 0.0;
  std::vector<Belief> beliefs_;
  // Successors(): per observation, next states and their mass.
  Scratch scratch_;
  std::vector<std::vector<std::pair<int32_t, double>>>& per_obs_ = scratch_.per_obs;
  std::vector<int32_t>& seen_obs_ = scratch_.seen_obs;
};

absl::Status BeliefBound::Builder::Tables(const Model& model, const Limits& limits) {
  if (model.num_states() > limits.max_states) {  // before listing millions of states
    return absl::FailedPreconditionError(absl::StrCat(
        "the belief bound needs at most ", limits.max_states, " states; ", model.name(),
        " has ", model.num_states()));
  }
  const std::vector<State> states = model.States();
  if (static_cast<int64_t>(states.size()) > limits.max_states) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the belief bound needs at most ", limits.max_states, " states; ", model.name(),
        " has ", states.size()));
  }
  bound_.num_states_ = static_cast<int32_t>(states.size());
  bound_.num_actions_ = model.num_actions();
  for (size_t i = 0; i < states.size(); ++i) {
    if (!bound_.index_.emplace(states[i], static_cast<int32_t>(i)).second) {
      return absl::FailedPreconditionError(
          absl::StrCat(model.name(), " lists state ", states[i], " twice"));
    }
  }
  terminal_.assign(n(), 0);
  bound_.rewards_.assign(static_cast<size_t>(n()) * actions(), 0.0);
  bound_.offsets_.assign(static_cast<size_t>(n()) * actions() + 1, 0);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int32_t i = 0; i < n(); ++i) {
    terminal_[i] = model.IsTerminal(states[i]) ? 1 : 0;
    for (int a = 0; a < actions(); ++a) {
      const size_t k = static_cast<size_t>(i) * actions() + a;
      if (!terminal_[i]) {
        for (const Transition& t : model.Transitions(states[i], a)) {
          const auto next = bound_.index_.find(t.next);
          if (next == bound_.index_.end()) {
            return absl::FailedPreconditionError(absl::StrCat(
                model.name(), ": a transition reaches state ", t.next,
                ", which States() does not list"));
          }
          bound_.outcomes_.push_back({next->second, t.observation, t.probability});
          bound_.rewards_[k] += t.probability * t.reward;
          lo = std::min(lo, t.reward);
          hi = std::max(hi, t.reward);
          if (static_cast<int64_t>(bound_.outcomes_.size()) > limits.max_outcomes) {
            return absl::FailedPreconditionError(absl::StrCat(
                "the belief bound needs at most ", limits.max_outcomes,
                " transition outcomes; ", model.name(), " has more"));
          }
        }
      }
      bound_.offsets_[k + 1] = bound_.outcomes_.size();
    }
  }
  reward_range_ = hi > lo ? hi - lo : 1.0;
  bound_.num_observations_ = model.num_observations();
  return absl::OkStatus();
}

void BeliefBound::Builder::BlindVectors() {
  // From min(0, R_min) / (1 - gamma), below every policy's value, the blind
  // evaluation operator climbs towards the blind policy's value and, being
  // monotone, never passes it.
  double r_min = 0.0;
  for (double r : bound_.rewards_) r_min = std::min(r_min, r);
  const double floor = r_min / (1.0 - gamma_);
  const int sweeps =
      std::min(5000, static_cast<int>(std::ceil(std::log(1e-10) / std::log(gamma_))));
  std::vector<double>& alphas = bound_.alphas_;
  alphas.clear();
  std::vector<double> v(n()), next(n());
  for (int a = 0; a < actions(); ++a) {
    for (int32_t i = 0; i < n(); ++i) v[i] = terminal_[i] ? 0.0 : floor;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      for (int32_t i = 0; i < n(); ++i) {
        if (terminal_[i]) {
          next[i] = 0.0;
          continue;
        }
        double future = 0.0;
        for (const Outcome& o : bound_.Outcomes(i, a)) future += o.probability * v[o.next];
        next[i] = bound_.rewards_[static_cast<size_t>(i) * actions() + a] + gamma_ * future;
      }
      v.swap(next);
    }
    alphas.insert(alphas.end(), v.begin(), v.end());
  }
  bound_.IndexByState();
}

bool BeliefBound::Builder::Successor(int32_t o, Belief* out) {
  out->clear();
  std::sort(per_obs_[o].begin(), per_obs_[o].end());
  double total = 0.0;
  for (const auto& [s, m] : per_obs_[o]) total += m;
  if (!(total > 0)) return false;
  for (const auto& [s, m] : per_obs_[o]) {
    if (terminal_[s]) continue;  // nothing more happens there
    out->states.push_back(s);
    out->probabilities.push_back(m / total);
  }
  return !out->states.empty();
}

std::vector<double> BeliefBound::Builder::MdpValues(int sweeps) const {
  std::vector<double> v(n(), 0.0), next(n());
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (int32_t i = 0; i < n(); ++i) {
      double best = terminal_[i] ? 0.0 : -std::numeric_limits<double>::infinity();
      for (int a = 0; a < actions() && !terminal_[i]; ++a) {
        double q = bound_.rewards_[static_cast<size_t>(i) * actions() + a];
        for (const Outcome& o : bound_.Outcomes(i, a)) q += gamma_ * o.probability * v[o.next];
        best = std::max(best, q);
      }
      next[i] = best;
    }
    v.swap(next);
  }
  bound_.work_ += static_cast<int64_t>(sweeps) * static_cast<int64_t>(bound_.outcomes_.size());
  return v;
}

void BeliefBound::Builder::ReachableBeliefs(const Belief& start, int max_beliefs) {
  // Beliefs are told apart at a resolution of 1e-9: finer differences are
  // rounding, and would keep listing the same belief.
  auto key = [](const Belief& b) {
    std::string k;
    for (size_t i = 0; i < b.states.size(); ++i) {
      const int64_t q = std::llround(b.probabilities[i] * 1e9);
      if (q == 0) continue;
      k.append(reinterpret_cast<const char*>(&b.states[i]), sizeof(int32_t));
      k.append(reinterpret_cast<const char*>(&q), sizeof(q));
    }
    return k;
  };
  absl::flat_hash_set<std::string> known;
  beliefs_.clear();
  beliefs_.push_back(start);
  known.insert(key(start));
  auto full = [&] { return static_cast<int>(beliefs_.size()) >= max_beliefs; };

  // Breadth first, up to half the beliefs: every short history, which is
  // where information is gathered and first used.
  const int breadth = std::max(1, max_beliefs / 2);
  Belief b;
  bool exhausted = true;
  for (size_t next = 0; next < beliefs_.size() && exhausted; ++next) {
    for (int a = 0; a < actions() && exhausted; ++a) {
      Successors(beliefs_[next], a);
      for (int32_t o : seen_obs_) {
        if (static_cast<int>(beliefs_.size()) >= breadth) {
          exhausted = false;
          break;
        }
        if (Successor(o, &b) && known.insert(key(b)).second) beliefs_.push_back(b);
      }
    }
  }
  if (exhausted) return;  // every reachable belief is listed

  // The rest along simulated histories as long as the horizon, so that
  // beliefs far from the start, near a distant goal, are backed up too:
  // each step takes, at even odds, a uniformly random action or the action
  // best for the belief by the fully observed MDP's values (QMDP), and an
  // observation drawn from its probability. The generator is fixed, as in
  // Perseus.
  const int horizon =
      std::min(1000, static_cast<int>(std::ceil(std::log(0.01) / std::log(gamma_))));
  const int sweeps =
      std::min(5000, static_cast<int>(std::ceil(std::log(1e-6) / std::log(gamma_))));
  const std::vector<double> mdp = MdpValues(sweeps);
  Rng rng(0x243f6a8885a308d3ULL);
  const int64_t max_steps = int64_t{50} * max_beliefs;
  int64_t steps = 0;
  while (!full() && steps < max_steps && !Stopped()) {
    Belief at = start;
    for (int t = 0; t < horizon && !full() && steps < max_steps; ++t, ++steps) {
      int action = static_cast<int>(rng.Uniform(static_cast<uint32_t>(actions())));
      if (rng.Uniform(2) == 0) {
        double best = -std::numeric_limits<double>::infinity();
        for (int a = 0; a < actions(); ++a) {
          double q = 0.0;
          for (size_t k = 0; k < at.states.size(); ++k) {
            const int32_t i = at.states[k];
            double qi = bound_.rewards_[static_cast<size_t>(i) * actions() + a];
            const absl::Span<const Outcome> outcomes = bound_.Outcomes(i, a);
            for (const Outcome& o : outcomes) qi += gamma_ * o.probability * mdp[o.next];
            q += at.probabilities[k] * qi;
            bound_.work_ += static_cast<int64_t>(outcomes.size());
          }
          if (q > best) {
            best = q;
            action = a;
          }
        }
      }
      Successors(at, action);
      if (seen_obs_.empty()) break;
      double total = 0.0;
      for (int32_t o : seen_obs_) {
        for (const auto& [s, m] : per_obs_[o]) total += m;
      }
      double u = rng.UniformDouble() * total;
      int32_t observation = seen_obs_.back();
      for (int32_t o : seen_obs_) {
        double mass = 0.0;
        for (const auto& [s, m] : per_obs_[o]) mass += m;
        if (u < mass) {
          observation = o;
          break;
        }
        u -= mass;
      }
      if (!Successor(observation, &b)) break;  // the history ended
      if (known.insert(key(b)).second) beliefs_.push_back(b);
      at = b;
    }
  }
}

double BeliefBound::Builder::Best(const Belief& b, size_t* which) {
  return bound_.MaxDot(
      b.states.size(), [&](size_t j) { return std::make_pair(b.states[j], b.probabilities[j]); },
      scratch_, which);
}

void BeliefBound::Builder::Backup(const Belief& b, std::vector<double>* out) {
  const std::vector<double>& alphas = bound_.alphas_;
  double best_value = -std::numeric_limits<double>::infinity();
  int best_action = 0;
  std::vector<size_t> best_choice, choice;
  size_t fallback = 0;
  Best(b, &fallback);
  for (int a = 0; a < actions(); ++a) {
    Successors(b, a);
    choice.assign(per_obs_.size(), fallback);
    double value = 0.0;
    for (size_t k = 0; k < b.states.size(); ++k) {
      value += b.probabilities[k] * bound_.rewards_[static_cast<size_t>(b.states[k]) * actions() + a];
    }
    for (int32_t o : seen_obs_) {
      const std::vector<std::pair<int32_t, double>>& mass = per_obs_[o];
      bound_.work_ += static_cast<int64_t>(Count(alphas) * mass.size());
      value += gamma_ * bound_.MaxDot(mass.size(), [&](size_t j) { return mass[j]; }, scratch_,
                                      &choice[o]);
    }
    if (value > best_value) {
      best_value = value;
      best_action = a;
      best_choice = choice;
    }
  }
  // The plan "best_action, then the vector chosen for each observation",
  // valued from every state.
  const size_t base = out->size();
  out->resize(base + n(), 0.0);
  bound_.work_ += static_cast<int64_t>(bound_.offsets_[static_cast<size_t>(n()) * actions()] /
                                       actions());
  for (int32_t i = 0; i < n(); ++i) {
    if (terminal_[i]) continue;
    double future = 0.0;
    for (const Outcome& o : bound_.Outcomes(i, best_action)) {
      future += o.probability * Alpha(alphas, best_choice[o.observation])[o.next];
    }
    (*out)[base + i] =
        bound_.rewards_[static_cast<size_t>(i) * actions() + best_action] + gamma_ * future;
  }
}

void BeliefBound::Builder::Perseus(int64_t max_work) {
  std::vector<double>& alphas = bound_.alphas_;
  const size_t m = beliefs_.size();
  std::vector<double> value(m);
  size_t unused;
  for (size_t k = 0; k < m; ++k) value[k] = Best(beliefs_[k], &unused);
  // The order of the backups within a sweep comes from a fixed generator:
  // the bound is the same on every run.
  Rng rng(0x9e3779b97f4a7c15ULL);
  std::vector<double> improved(m);
  std::vector<size_t> open;
  const double tolerance = 1e-9 * reward_range_;
  while (bound_.work_ < max_work && !Stopped()) {
    std::vector<double> next;
    std::fill(improved.begin(), improved.end(), -std::numeric_limits<double>::infinity());
    open.resize(m);
    for (size_t k = 0; k < m; ++k) open[k] = k;
    while (!open.empty()) {
      const size_t pick = rng.Uniform(static_cast<uint32_t>(open.size()));
      const Belief& b = beliefs_[open[pick]];
      const size_t base = next.size();
      if (bound_.work_ < max_work && !Stopped()) {
        Backup(b, &next);
        ++bound_.backups_;
      }
      if (next.size() == base ||
          Dot(next.data() + base, b) < value[open[pick]]) {
        // Keep the old vector that is best here, so no belief loses value.
        next.resize(base);
        size_t which;
        Best(b, &which);
        next.insert(next.end(), Alpha(alphas, which), Alpha(alphas, which) + n());
      }
      const double* added = next.data() + base;
      size_t w = 0;
      for (size_t k : open) bound_.work_ += static_cast<int64_t>(beliefs_[k].states.size());
      for (size_t r = 0; r < open.size(); ++r) {
        const size_t k = open[r];
        improved[k] = std::max(improved[k], Dot(added, beliefs_[k]));
        if (improved[k] < value[k]) open[w++] = k;
      }
      open.resize(w);
    }
    double rise = 0.0;
    for (size_t k = 0; k < m; ++k) {
      rise = std::max(rise, improved[k] - value[k]);
      value[k] = std::max(value[k], improved[k]);
    }
    alphas.swap(next);
    bound_.IndexByState();
    if (rise > tolerance) continue;
    // A sweep closes a belief as soon as some new vector keeps its value,
    // without backing it up; a sweep without a rise is therefore no proof
    // of convergence. Back up every belief: stop only if none rises.
    std::vector<double> added;
    for (size_t k = 0; k < m && bound_.work_ < max_work && !Stopped(); ++k) {
      const size_t base = added.size();
      Backup(beliefs_[k], &added);
      ++bound_.backups_;
      const double v = Dot(added.data() + base, beliefs_[k]);
      if (v > value[k] + tolerance) {
        value[k] = v;
      } else {
        added.resize(base);
      }
    }
    if (added.empty()) break;
    alphas.insert(alphas.end(), added.begin(), added.end());
    bound_.IndexByState();
  }
}

absl::StatusOr<std::shared_ptr<const BeliefBound>> BeliefBound::Build(
    const Model& model, double gamma, const Limits& limits,
    const std::function<absl::Status()>& interrupted) {
  if (!model.enumerable()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the belief bound needs a model that lists its distributions; ", model.name(),
        " does not"));
  }
  if (!(gamma > 0 && gamma < 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the belief bound needs a discount in (0, 1), got ", gamma));
  }
  std::shared_ptr<BeliefBound> bound(new BeliefBound());
  bound->gamma_ = gamma;
  Builder builder(*bound, gamma, interrupted);
  if (absl::Status s = builder.Tables(model, limits); !s.ok()) return s;
  Scratch scratch;
  Belief start;
  for (const auto& [s, p] : model.InitialDistribution()) {
    const auto i = bound->index_.find(s);
    if (i == bound->index_.end()) {
      return absl::FailedPreconditionError(
          absl::StrCat(model.name(), ": an initial state is not among States()"));
    }
    start.states.push_back(i->second);
    start.probabilities.push_back(p);
  }
  builder.BlindVectors();
  bound->blind_initial_value_ = bound->Value(start, scratch);
  builder.ReachableBeliefs(start, std::max(1, limits.max_beliefs));
  builder.Perseus(limits.max_work);
  if (!builder.stop().ok()) return builder.stop();
  bound->initial_value_ = bound->Value(start, scratch);
  return std::shared_ptr<const BeliefBound>(std::move(bound));
}

}  // namespace pomcpe
