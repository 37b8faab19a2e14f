// Copyright 2026 The pomcpe Authors.

#include "domains/pomdp_file/file_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "port/status_reason.h"

namespace pomcpe {
namespace {

struct Span {
  int lo;
  int hi;
};
Span SpanOf(int index, int count) {
  return index == RewardRule::kAny ? Span{0, count - 1} : Span{index, index};
}

}  // namespace

absl::StatusOr<std::unique_ptr<FileModel>> FileModel::Create(
    Pomdp pomdp, const FileModelOptions& options) {
  const RowSampling sampling = options.sampling;
  std::unique_ptr<FileModel> model(new FileModel(std::move(pomdp)));
  const Pomdp& p = model->pomdp_;
  model->start_.num_rows = 1;
  model->start_.num_cols = p.num_states;
  model->start_.row_start = {0};
  for (int s = 0; s < p.num_states; ++s) {
    if (p.start[s] > 0) {
      model->start_.col.push_back(s);
      model->start_.value.push_back(p.start[s]);
    }
  }
  model->start_.row_start.push_back(model->start_.nonzeros());
  model->start_sampler_ = RowSampler(&model->start_, sampling);
  model->transition_sampler_ = RowSampler(&model->pomdp_.transition, sampling);
  model->observation_sampler_ = RowSampler(&model->pomdp_.observation, sampling);
  absl::Status compiled = model->CompileRewards(options.limits);
  if (!compiled.ok()) return compiled;
  if (options.mdp_rollout) {
    absl::Status solved = model->SolveUnderlyingMdp(options.limits);
    if (!solved.ok()) return solved;
  }
  return model;
}

// Applies the rules in file order to the transitions they cover, so that the
// last matching rule wins, as in pomdp-solve's getImmediateReward().
absl::Status FileModel::CompileRewards(const PomdpLimits& limits) {
  const Pomdp& p = pomdp_;
  const SparseRows& t = p.transition;
  const int m = p.num_observations;
  const int64_t max_writes = limits.max_compile_writes;
  LoadProgress progress(limits);
  reward_.assign(t.nonzeros(), 0.0);
  reward_slot_.assign(t.nonzeros(), -1);
  reward_by_observation_.clear();
  int64_t writes = 0;
  // |O| rewards for transition k, allocated only within the limit: nullptr
  // past it (a 147-byte file can ask for 30 000 x 16 384 of them).
  auto by_observation = [&](int64_t k) -> double* {
    if (reward_slot_[k] < 0) {
      const int64_t size = static_cast<int64_t>(reward_by_observation_.size());
      if (size + m > limits.max_compiled_rewards) return nullptr;
      reward_slot_[k] = size;
      reward_by_observation_.resize(size + m, reward_[k]);
      writes += m;
    }
    return &reward_by_observation_[reward_slot_[k]];
  };
  const absl::Status too_many = AtServerLimit(absl::InvalidArgumentError(absl::StrCat(
      "the R entries make rewards depend on the observation for more transitions than the "
      "limit of ", limits.max_compiled_rewards, " compiled rewards allows (", m,
      " per transition)")));
  auto set_row = [&](int64_t k, const double* values) {
    bool constant = true;
    for (int o = 1; o < m && constant; ++o) constant = values[o] == values[0];
    if (constant) {
      reward_[k] = values[0];
      reward_slot_[k] = -1;
      return true;
    }
    double* out = by_observation(k);
    if (out == nullptr) return false;
    std::copy(values, values + m, out);
    writes += m;
    return true;
  };
  for (const RewardRule& rule : p.rewards) {
    const Span as = SpanOf(rule.action, p.num_actions);
    const Span ss = SpanOf(rule.state, p.num_states);
    for (int a = as.lo; a <= as.hi; ++a) {
      for (int s = ss.lo; s <= ss.hi; ++s) {
        const int64_t r = int64_t{a} * p.num_states + s;
        int64_t begin = t.row_start[r], end = t.row_start[r + 1];
        if (rule.shape != RewardRule::Shape::kMatrix && rule.next_state != RewardRule::kAny) {
          const auto first = t.col.begin();
          const auto it = std::lower_bound(first + begin, first + end, rule.next_state);
          if (it == first + end || *it != rule.next_state) continue;  // s' unreachable
          begin = it - first;
          end = begin + 1;
        }
        writes += 1 + (end - begin);
        if (writes > max_writes) {
          return AtServerLimit(absl::InvalidArgumentError(absl::StrCat(
              "the R entries need more than the limit of ", max_writes,
              " writes to compile (wildcard rules over many transitions)")));
        }
        if (absl::Status go_on = progress.Add(1 + (end - begin)); !go_on.ok()) return go_on;
        for (int64_t k = begin; k < end; ++k) {
          switch (rule.shape) {
            case RewardRule::Shape::kSingle:
              if (rule.observation == RewardRule::kAny) {
                reward_[k] = rule.values[0];
                reward_slot_[k] = -1;
              } else {
                double* out = by_observation(k);
                if (out == nullptr) return too_many;
                out[rule.observation] = rule.values[0];
              }
              break;
            case RewardRule::Shape::kRow:
              if (!set_row(k, rule.values.data())) return too_many;
              break;
            case RewardRule::Shape::kMatrix:
              if (!set_row(k, rule.values.data() + int64_t{t.col[k]} * m)) return too_many;
              break;
          }
        }
      }
    }
  }
  // The reward range over what can happen: transitions with p > 0 and, where
  // the reward depends on o, observations with p > 0.
  min_reward_ = std::numeric_limits<double>::infinity();
  max_reward_ = -std::numeric_limits<double>::infinity();
  for (int64_t r = 0; r < t.num_rows; ++r) {
    const int a = static_cast<int>(r / p.num_states);
    for (int64_t k = t.row_start[r]; k < t.row_start[r + 1]; ++k) {
      if (reward_slot_[k] < 0) {
        min_reward_ = std::min(min_reward_, reward_[k]);
        max_reward_ = std::max(max_reward_, reward_[k]);
        continue;
      }
      const int64_t orow = int64_t{a} * p.num_states + t.col[k];
      for (int64_t j = p.observation.row_start[orow]; j < p.observation.row_start[orow + 1];
           ++j) {
        const double v = reward_by_observation_[reward_slot_[k] + p.observation.col[j]];
        min_reward_ = std::min(min_reward_, v);
        max_reward_ = std::max(max_reward_, v);
      }
    }
  }
  return absl::OkStatus();
}

// Gauss-Seidel value iteration on Q(s, a) = sum_s' T(a, s, s') (E_o[R] + g V(s')).
// An undiscounted file (concert.pomdp) is solved at g = 0.99 so that the
// values stay finite; only the greedy action is kept.
absl::Status FileModel::SolveUnderlyingMdp(const PomdpLimits& limits) {
  const int64_t max_work = limits.max_value_iteration_work;
  LoadProgress progress(limits);
  const Pomdp& p = pomdp_;
  const SparseRows& t = p.transition;
  const int n = p.num_states;
  const double gamma = std::min(discount(), 0.99);
  // Expected immediate reward of each transition entry.
  std::vector<double> expected(t.nonzeros());
  for (int64_t r = 0; r < t.num_rows; ++r) {
    const int64_t base = (r / n) * n;
    for (int64_t k = t.row_start[r]; k < t.row_start[r + 1]; ++k) {
      if (reward_slot_[k] < 0) {
        expected[k] = reward_[k];
        continue;
      }
      const int64_t orow = base + t.col[k];
      double e = 0;
      for (int64_t j = p.observation.row_start[orow]; j < p.observation.row_start[orow + 1];
           ++j) {
        e += p.observation.value[j] * reward_by_observation_[reward_slot_[k] + p.observation.col[j]];
      }
      expected[k] = e;
    }
  }
  std::vector<double> value(n, 0.0);
  mdp_action_.assign(n, 0);
  const double tolerance = 1e-9 * std::max(1.0, max_reward_ - min_reward_);
  int64_t work = 0;
  while (work < max_work) {
    double change = 0;
    for (int s = 0; s < n; ++s) {
      double best = -std::numeric_limits<double>::infinity();
      for (int a = 0; a < p.num_actions; ++a) {
        const int64_t r = int64_t{a} * n + s;
        double q = 0;
        for (int64_t k = t.row_start[r]; k < t.row_start[r + 1]; ++k) {
          q += t.value[k] * (expected[k] + gamma * value[t.col[k]]);
        }
        work += t.row_start[r + 1] - t.row_start[r];
        absl::Status go_on = progress.Add(t.row_start[r + 1] - t.row_start[r] + 1);
        if (!go_on.ok()) return go_on;
        if (q > best) {
          best = q;
          mdp_action_[s] = a;
        }
      }
      change = std::max(change, std::abs(best - value[s]));
      value[s] = best;
    }
    if (change <= tolerance) break;
  }
  return absl::OkStatus();
}

std::vector<State> FileModel::States() const {
  std::vector<State> states(pomdp_.num_states);
  for (int s = 0; s < pomdp_.num_states; ++s) states[s] = static_cast<State>(s);
  return states;
}

std::vector<std::pair<State, double>> FileModel::InitialDistribution() const {
  std::vector<std::pair<State, double>> out;
  for (int64_t k = 0; k < start_.nonzeros(); ++k) {
    out.emplace_back(static_cast<State>(start_.col[k]), start_.value[k]);
  }
  return out;
}

std::vector<Transition> FileModel::Transitions(State s, int action) const {
  const Pomdp& p = pomdp_;
  const int64_t base = int64_t{action} * p.num_states;
  const int64_t r = base + static_cast<int64_t>(s);
  std::vector<Transition> out;
  for (int64_t k = p.transition.row_start[r]; k < p.transition.row_start[r + 1]; ++k) {
    const int32_t next = p.transition.col[k];
    const int64_t orow = base + next;
    for (int64_t j = p.observation.row_start[orow]; j < p.observation.row_start[orow + 1];
         ++j) {
      const int32_t o = p.observation.col[j];
      const double reward =
          reward_slot_[k] < 0 ? reward_[k] : reward_by_observation_[reward_slot_[k] + o];
      out.push_back({static_cast<State>(next), o, reward,
                     p.transition.value[k] * p.observation.value[j]});
    }
  }
  return out;
}

int64_t FileModel::bytes() const {
  auto rows = [](const SparseRows& r) {
    return static_cast<int64_t>(r.row_start.size() * sizeof(int64_t) +
                                r.col.size() * sizeof(int32_t) +
                                r.value.size() * sizeof(double));
  };
  return rows(pomdp_.transition) + rows(pomdp_.observation) + transition_sampler_.bytes() +
         observation_sampler_.bytes() +
         static_cast<int64_t>(reward_.size() * sizeof(double) +
                              reward_slot_.size() * sizeof(int64_t) +
                              reward_by_observation_.size() * sizeof(double));
}

}  // namespace pomcpe
