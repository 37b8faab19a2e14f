// Copyright 2026 The pomcpe Authors.
//
// A domain whose model throws where a test says: Tiger (Kaelbling, Littman
// & Cassandra 1998: listen, open-left, open-right; the tiger heard on the
// right side with probability 0.85), with every entry point of
// pomcpe/model.h able to throw at its N-th call. It is what a plugin with a
// bug looks like to the server, the experiment runner and `pomcpe run`.
//
// Parameters:
//   throw_in   the entry point that throws, or none (see kEntries);
//   after      calls of it that succeed before the first throw;
//   throws     throws before it works again (0: it never does);
//   exception  std (a std::runtime_error whose what() is `what`) or other
//              (an int: a C++ exception that is no std::exception);
//   what       the std exception's message;
//   instance   any text: a distinct value gives distinct counts.
// The counts above belong to the parameters, not to one model instance: the
// server builds a model anew when no session holds it (a CreateSession that
// failed, a restore), and a fault that has been thrown its `throws` times
// stays spent.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "pomcpe/plugin.h"

namespace {

using pomcpe::State;

enum class Entry {
  kNone,
  kStep,
  kInitial,
  kTerminal,
  kValidState,
  kStateName,
  kActionName,
  kObservationName,
  kLikelihood,
  kMemory,
  kRolloutAction,
  kTransitions,
  kRewardRange,
};

struct EntryName {
  const char* name;
  Entry entry;
};
constexpr EntryName kEntries[] = {
    {"none", Entry::kNone},
    {"step", Entry::kStep},
    {"initial", Entry::kInitial},
    {"terminal", Entry::kTerminal},
    {"valid_state", Entry::kValidState},
    {"state_name", Entry::kStateName},
    {"action_name", Entry::kActionName},
    {"observation_name", Entry::kObservationName},
    {"likelihood", Entry::kLikelihood},
    {"memory", Entry::kMemory},
    {"rollout_action", Entry::kRolloutAction},
    {"transitions", Entry::kTransitions},
    {"reward_range", Entry::kRewardRange},
};

constexpr double kAccuracy = 0.85;

struct Counts {
  std::atomic<int64_t> calls{0};
  std::atomic<int64_t> thrown{0};
};

std::shared_ptr<Counts> CountsFor(const pomcpe::DomainParams& params) {
  std::string key;
  for (const auto& [name, value] : params) absl::StrAppend(&key, name, "=", value, ";");
  static std::mutex mu;
  static auto* const counts = new std::map<std::string, std::shared_ptr<Counts>>();
  std::lock_guard<std::mutex> lock(mu);
  std::shared_ptr<Counts>& c = (*counts)[key];
  if (c == nullptr) c = std::make_shared<Counts>();
  return c;
}

class FaultyTiger final : public pomcpe::Model {
 public:
  FaultyTiger(Entry entry, int64_t after, int64_t throws, bool std_exception, std::string what,
              std::shared_ptr<Counts> counts)
      : counts_(std::move(counts)),
        entry_(entry),
        after_(after),
        throws_(throws),
        std_exception_(std_exception),
        what_(std::move(what)) {}

  std::string name() const override { return "faulty_tiger"; }
  int num_actions() const override { return 3; }
  int num_observations() const override { return 2; }
  int64_t num_states() const override { return 2; }
  std::string ActionName(int a) const override {
    Maybe(Entry::kActionName);
    static const char* const kNames[] = {"listen", "open-left", "open-right"};
    return kNames[a];
  }
  std::string ObservationName(int o) const override {
    Maybe(Entry::kObservationName);
    return o == 0 ? "tiger-left" : "tiger-right";
  }
  std::string StateToString(State s) const override {
    Maybe(Entry::kStateName);
    return s == 0 ? "tiger-left" : "tiger-right";
  }
  double discount() const override { return 0.95; }
  double min_reward() const override {
    Maybe(Entry::kRewardRange);
    return -100;
  }
  double max_reward() const override { return 10; }
  bool episodic() const override { return false; }
  State SampleInitialState(pomcpe::Rng& rng) const override {
    Maybe(Entry::kInitial);
    return rng.Uniform(2);
  }
  pomcpe::StepResult Step(State s, int action, pomcpe::Rng& rng) const override {
    Maybe(Entry::kStep);
    if (action == 0) {
      const bool right = rng.UniformDouble() < kAccuracy ? s == 1 : s == 0;
      return {s, right ? 1 : 0, -1.0, false, pomcpe::Outcome::kNone};
    }
    const bool gold = (action == 1) == (s == 1);  // opening the door away from the tiger
    return {rng.Uniform(2), static_cast<int>(rng.Uniform(2)), gold ? 10.0 : -100.0, false,
            gold ? pomcpe::Outcome::kSuccess : pomcpe::Outcome::kFailure};
  }
  bool IsTerminal(State) const override {
    Maybe(Entry::kTerminal);
    return false;
  }
  bool IsValidState(State s) const override {
    Maybe(Entry::kValidState);
    return s < 2;
  }
  bool has_rollout_policy() const override {
    return entry_ == Entry::kMemory || entry_ == Entry::kRolloutAction;
  }
  uint64_t UpdateMemory(uint64_t memory, int, int) const override {
    Maybe(Entry::kMemory);
    return memory + 1;
  }
  int RolloutAction(State, uint64_t, pomcpe::Rng& rng) const override {
    Maybe(Entry::kRolloutAction);
    return static_cast<int>(rng.Uniform(3));
  }
  bool has_observation_probability() const override { return true; }
  double ObservationProbability(State next, int action, int observation) const override {
    Maybe(Entry::kLikelihood);
    if (action != 0) return 0.5;
    return (observation == static_cast<int>(next)) ? kAccuracy : 1 - kAccuracy;
  }
  bool enumerable() const override { return true; }
  std::vector<State> States() const override { return {0, 1}; }
  std::vector<std::pair<State, double>> InitialDistribution() const override {
    return {{0, 0.5}, {1, 0.5}};
  }
  std::vector<pomcpe::Transition> Transitions(State s, int action) const override {
    Maybe(Entry::kTransitions);
    if (action == 0) {
      return {{s, static_cast<int>(s), -1.0, kAccuracy},
              {s, static_cast<int>(1 - s), -1.0, 1 - kAccuracy}};
    }
    const double r = (action == 1) == (s == 1) ? 10.0 : -100.0;
    std::vector<pomcpe::Transition> out;
    for (State next = 0; next < 2; ++next) {
      for (int o = 0; o < 2; ++o) out.push_back({next, o, r, 0.25});
    }
    return out;
  }

 private:
  void Maybe(Entry entry) const {
    if (entry != entry_) return;
    if (counts_->calls.fetch_add(1, std::memory_order_relaxed) < after_) return;
    if (throws_ > 0 && counts_->thrown.fetch_add(1, std::memory_order_relaxed) >= throws_) return;
    if (std_exception_) throw std::runtime_error(what_);
    throw 7;
  }

  const std::shared_ptr<Counts> counts_;
  const Entry entry_;
  const int64_t after_;
  const int64_t throws_;
  const bool std_exception_;
  const std::string what_;
};

absl::StatusOr<std::unique_ptr<pomcpe::Model>> MakeFaultyTiger(const pomcpe::DomainParams& p) {
  Entry entry = Entry::kNone;
  bool known = false;
  std::vector<std::string> names;
  for (const EntryName& e : kEntries) {
    names.push_back(e.name);
    if (p.at("throw_in") == e.name) {
      entry = e.entry;
      known = true;
    }
  }
  if (!known) {
    return absl::InvalidArgumentError(absl::StrCat("faulty_tiger: parameter throw_in must be one of ",
                                                   absl::StrJoin(names, ", ")));
  }
  int64_t after = 0, throws = 0;
  if (!absl::SimpleAtoi(p.at("after"), &after) || after < 0) {
    return absl::InvalidArgumentError("faulty_tiger: parameter after must be an integer >= 0");
  }
  if (!absl::SimpleAtoi(p.at("throws"), &throws) || throws < 0) {
    return absl::InvalidArgumentError("faulty_tiger: parameter throws must be an integer >= 0");
  }
  const std::string& exception = p.at("exception");
  if (exception != "std" && exception != "other") {
    return absl::InvalidArgumentError("faulty_tiger: parameter exception must be std or other");
  }
  return std::make_unique<FaultyTiger>(entry, after, throws, exception == "std", p.at("what"),
                                       CountsFor(p));
}

void Register(pomcpe::DomainRegistrar& registrar) {
  registrar.Add({
      .name = "faulty_tiger",
      .description = "Tiger whose model throws where its parameters say, for tests",
      .parameters = {{"throw_in", "none", "the entry point that throws, or none"},
                     {"after", "0", "calls of it that succeed first, an integer >= 0"},
                     {"throws", "0", "throws before it works again (0: never), an integer >= 0"},
                     {"exception", "std", "std (std::runtime_error) or other (an int)"},
                     {"what", "injected fault", "the std exception's message"},
                     {"instance", "", "any text; another value gives another model"}},
      .factory = MakeFaultyTiger,
  });
}

}  // namespace

POMCPE_DOMAIN_PLUGIN(Register)
