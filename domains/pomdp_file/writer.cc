// Copyright 2026 The pomcpe Authors.

#include "domains/pomdp_file/writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace pomcpe {
namespace {

// The shortest text that reads back as exactly `v`; a negative value as a
// sign and a number, which is what the grammar has.
std::string Number(double v) {
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, r.ptr);
}

// Sums and quotients of probabilities may round to just above 1, which the
// grammar refuses.
std::string Probability(double p) { return Number(std::min(1.0, p)); }

// Names as identifiers of the format ([A-Za-z][A-Za-z0-9_-]*), unique, and
// not reserved words: other characters become '_', a name that does not start
// with a letter gets `prefix`, and clashes get their index appended.
std::vector<std::string> Identifiers(const std::vector<std::string>& raw, char prefix) {
  static const absl::flat_hash_set<std::string>* reserved = new absl::flat_hash_set<std::string>{
      "discount", "values", "states", "actions", "observations", "T", "O", "R", "uniform",
      "identity", "reward", "cost", "start", "include", "exclude", "reset"};
  std::vector<std::string> out;
  absl::flat_hash_set<std::string> taken;
  for (size_t i = 0; i < raw.size(); ++i) {
    std::string name;
    for (char c : raw[i]) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                      (c >= '0' && c <= '9') || c == '_' || c == '-';
      name.push_back(ok ? c : '_');
    }
    if (name.empty() || !((name[0] >= 'a' && name[0] <= 'z') || (name[0] >= 'A' && name[0] <= 'Z'))) {
      name.insert(name.begin(), prefix);
    }
    if (reserved->contains(name)) name += "_";
    if (taken.contains(name)) name = absl::StrCat(name, "_", i);
    taken.insert(name);
    out.push_back(std::move(name));
  }
  return out;
}

}  // namespace

absl::StatusOr<std::string> WritePomdp(const Model& model, absl::string_view header,
                                       int64_t max_states) {
  if (!model.enumerable()) {
    return absl::FailedPreconditionError(
        absl::StrCat(model.name(), " cannot list its states, so it cannot be exported"));
  }
  const std::vector<State> states = model.States();
  if (static_cast<int64_t>(states.size()) > max_states) {
    return absl::FailedPreconditionError(absl::StrCat(model.name(), " has ", states.size(),
                                                      " states, more than the export limit of ",
                                                      max_states));
  }
  const int n = static_cast<int>(states.size());
  const int num_actions = model.num_actions();
  const int num_obs = model.num_observations();
  absl::flat_hash_map<State, int> index;
  for (int i = 0; i < n; ++i) index.emplace(states[i], i);

  std::vector<std::string> raw;
  for (State s : states) raw.push_back(model.StateToString(s));
  const std::vector<std::string> state_names = Identifiers(raw, 's');
  raw.clear();
  for (int a = 0; a < num_actions; ++a) raw.push_back(model.ActionName(a));
  const std::vector<std::string> action_names = Identifiers(raw, 'a');
  raw.clear();
  for (int o = 0; o < num_obs; ++o) raw.push_back(model.ObservationName(o));
  const std::vector<std::string> observation_names = Identifiers(raw, 'o');

  std::string t_lines, o_lines, r_lines;
  // O(a, s', .) as first seen, to hold every later transition into s' to it.
  std::vector<std::map<int, double>> obs_row(static_cast<size_t>(num_actions) * n);
  std::vector<bool> obs_known(obs_row.size(), false);
  for (int s = 0; s < n; ++s) {
    const bool terminal = model.IsTerminal(states[s]);
    for (int a = 0; a < num_actions; ++a) {
      std::vector<Transition> outcomes;
      if (terminal) {
        outcomes.push_back({states[s], -1, 0.0, 1.0});  // absorbing; observation below
      } else {
        outcomes = model.Transitions(states[s], a);
      }
      // Group by next state: T = sum of p, O = p / T.
      std::map<int, double> next_p;
      std::map<int, std::map<int, double>> next_obs;
      std::map<int, std::map<int, double>> reward;  // next -> o -> r
      for (const Transition& t : outcomes) {
        auto it = index.find(t.next);
        if (it == index.end()) {
          return absl::InvalidArgumentError(absl::StrCat(
              model.name(), ": a step from ", model.StateToString(states[s]),
              " reaches a state States() does not list"));
        }
        next_p[it->second] += t.probability;
        if (t.observation >= 0) {
          next_obs[it->second][t.observation] += t.probability;
          reward[it->second][t.observation] = t.reward;
        }
      }
      std::map<int, double> rewards_seen;
      for (const auto& [next, p] : next_p) {
        absl::StrAppend(&t_lines, "T: ", action_names[a], " : ", state_names[s], " : ",
                        state_names[next], " ", Probability(p), "\n");
        const size_t row = static_cast<size_t>(a) * n + next;
        if (terminal) continue;  // its observation row comes from entering transitions
        std::map<int, double> conditional;
        for (const auto& [o, q] : next_obs[next]) conditional[o] = q / p;
        if (!obs_known[row]) {
          obs_row[row] = conditional;
          obs_known[row] = true;
        } else {
          bool same = obs_row[row].size() == conditional.size();
          for (const auto& [o, q] : conditional) {
            auto it = obs_row[row].find(o);
            same = same && it != obs_row[row].end() && std::abs(it->second - q) <= 1e-9;
          }
          if (!same) {
            return absl::InvalidArgumentError(absl::StrCat(
                model.name(), ": the observation after ", model.ActionName(a), " into ",
                model.StateToString(states[next]),
                " depends on the state before it, which a .pomdp file cannot say"));
          }
        }
      }
      if (terminal) continue;
      // Rewards: one rule for the (a, s) pair when every outcome pays the
      // same, else one per (s', o).
      bool constant = true;
      double first = outcomes.empty() ? 0 : outcomes.front().reward;
      for (const Transition& t : outcomes) constant = constant && t.reward == first;
      if (constant) {
        if (first != 0) {
          absl::StrAppend(&r_lines, "R: ", action_names[a], " : ", state_names[s],
                          " : * : * ", Number(first), "\n");
        }
        continue;
      }
      for (const auto& [next, by_obs] : reward) {
        for (const auto& [o, r] : by_obs) {
          if (r == 0) continue;
          absl::StrAppend(&r_lines, "R: ", action_names[a], " : ", state_names[s], " : ",
                          state_names[next], " : ", observation_names[o], " ", Number(r), "\n");
        }
      }
    }
  }
  for (int a = 0; a < num_actions; ++a) {
    for (int next = 0; next < n; ++next) {
      const size_t row = static_cast<size_t>(a) * n + next;
      if (!obs_known[row]) {
        // Never entered under a (or only from itself while terminal): any
        // distribution is right; the first observation says so simply.
        absl::StrAppend(&o_lines, "O: ", action_names[a], " : ", state_names[next], " : ",
                        observation_names[0], " 1\n");
        continue;
      }
      for (const auto& [o, q] : obs_row[row]) {
        absl::StrAppend(&o_lines, "O: ", action_names[a], " : ", state_names[next], " : ",
                        observation_names[o], " ", Probability(q), "\n");
      }
    }
  }
  std::vector<double> start(n, 0.0);
  for (const auto& [s, p] : model.InitialDistribution()) {
    auto it = index.find(s);
    if (it == index.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat(model.name(), ": an initial state is not among States()"));
    }
    start[it->second] += p;
  }

  std::string out;
  for (absl::string_view line : absl::StrSplit(header, '\n')) {
    absl::StrAppend(&out, "# ", line, "\n");
  }
  absl::StrAppend(&out, "# Terminal states are absorbing with reward 0.\n\n");
  absl::StrAppend(&out, "discount: ", Number(model.discount()), "\nvalues: reward\n");
  auto list = [&out](absl::string_view section, const std::vector<std::string>& names) {
    absl::StrAppend(&out, section, ":");
    for (const std::string& name : names) absl::StrAppend(&out, " ", name);
    absl::StrAppend(&out, "\n");
  };
  list("states", state_names);
  list("actions", action_names);
  list("observations", observation_names);
  absl::StrAppend(&out, "start:");
  for (double p : start) absl::StrAppend(&out, " ", Probability(p));
  absl::StrAppend(&out, "\n\n", t_lines, "\n", o_lines, "\n", r_lines);
  return out;
}

}  // namespace pomcpe
