// Copyright 2026 The pomcpe Authors.
//
// Plugins for the loader's tests, one library per TEST_PLUGIN_KIND: a good
// one (two domains, a parameter with a range), and one for each refusal
// the loader must make at start-up.

#include <memory>
#include <stdexcept>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "pomcpe/plugin.h"

namespace {

// A counter that moves up or down; the observation is its value.
class Counter final : public pomcpe::Model {
 public:
  explicit Counter(int size) : size_(size) {}
  std::string name() const override { return "test_counter"; }
  int num_actions() const override { return 2; }
  int num_observations() const override { return size_; }
  int64_t num_states() const override { return size_; }
  std::string ActionName(int a) const override { return a == 0 ? "down" : "up"; }
  std::string ObservationName(int o) const override { return absl::StrCat("at_", o); }
  std::string StateToString(pomcpe::State s) const override { return absl::StrCat(s); }
  double discount() const override { return 0.9; }
  double min_reward() const override { return 0; }
  double max_reward() const override { return 1; }
  bool episodic() const override { return false; }
  pomcpe::State SampleInitialState(pomcpe::Rng&) const override { return 0; }
  pomcpe::StepResult Step(pomcpe::State s, int action, pomcpe::Rng&) const override {
    const int64_t next =
        action == 1 ? std::min<int64_t>(s + 1, size_ - 1) : std::max<int64_t>(int64_t(s) - 1, 0);
    return {static_cast<pomcpe::State>(next), static_cast<int>(next),
            next == size_ - 1 ? 1.0 : 0.0, false, pomcpe::Outcome::kNone};
  }
  bool IsTerminal(pomcpe::State) const override { return false; }

 private:
  const int size_;
};

absl::StatusOr<std::unique_ptr<pomcpe::Model>> MakeCounter(const pomcpe::DomainParams& p) {
  int size = 0;
  if (!absl::SimpleAtoi(p.at("size"), &size) || size < 2 || size > 100) {
    return absl::InvalidArgumentError(absl::StrCat(
        "test_counter: parameter size must be an integer in [2, 100], got '", p.at("size"), "'"));
  }
  return std::make_unique<Counter>(size);
}

[[maybe_unused]] pomcpe::PluginDomain CounterDomain(std::string name) {
  return {std::move(name), "a counter for the loader's tests",
          {{"size", "5", "number of values, an integer in [2, 100]"}}, MakeCounter};
}

[[maybe_unused]] void Register([[maybe_unused]] pomcpe::DomainRegistrar& registrar) {
#if TEST_PLUGIN_KIND == 0  // good: two domains
  registrar.Add(CounterDomain("test_counter"));
  registrar.Add(CounterDomain("test_counter_b"));
#elif TEST_PLUGIN_KIND == 2  // a name a built-in domain has
  registrar.Add(CounterDomain("tiger"));
#elif TEST_PLUGIN_KIND == 3  // a factory that throws
  registrar.Add({"test_thrower", "throws", {},
                 [](const pomcpe::DomainParams&) -> absl::StatusOr<std::unique_ptr<pomcpe::Model>> {
                   throw std::runtime_error("the simulator's licence file is missing");
                 }});
#elif TEST_PLUGIN_KIND == 4  // a default its own factory refuses
  pomcpe::PluginDomain d = CounterDomain("test_bad_default");
  d.parameters[0].default_value = "1";
  registrar.Add(std::move(d));
#elif TEST_PLUGIN_KIND == 5  // a name that is not one
  registrar.Add(CounterDomain("Test Counter"));
#elif TEST_PLUGIN_KIND == 6  // nothing
  (void)registrar;
#endif
}

}  // namespace

#if TEST_PLUGIN_KIND == 1
// Built against "another" ABI: it says so and registers nothing.
extern "C" __attribute__((visibility("default"))) int pomcpe_domain_plugin(
    int, pomcpe::DomainRegistrar*) {
  return pomcpe::kDomainPluginAbiVersion + 1;
}
#elif TEST_PLUGIN_KIND == 7
// No entry point at all.
extern "C" __attribute__((visibility("default"))) int some_other_function() { return 0; }
#else
POMCPE_DOMAIN_PLUGIN(Register)
#endif
