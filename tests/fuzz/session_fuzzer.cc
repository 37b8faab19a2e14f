// Copyright 2026 The pomcpe Authors.
//
// libFuzzer target for a planner session: the input is decoded into a domain,
// an algorithm and a sequence of Plan / Advance (valid and invalid actions and
// observations) / Belief calls. After every call the planner's invariants are
// checked: the root's particle multiset is consistent (counts sum to the
// total, the maintained entropy equals a recomputation), root action visits
// do not exceed the root's, a Plan runs exactly the simulations it was given,
// and a call that fails changes nothing.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "domains/registry.h"
#include "planner/planner.h"

namespace {

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant failed: %s\n", what);
    std::abort();
  }
}

class Input {
 public:
  Input(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  uint8_t Byte() { return pos_ < size_ ? data_[pos_++] : 0; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// What a failed call must leave exactly as it was.
struct Snapshot {
  int64_t nodes, visits, particles, distinct;
  double entropy;
  bool terminal;
  bool operator==(const Snapshot& o) const {
    return nodes == o.nodes && visits == o.visits && particles == o.particles &&
           distinct == o.distinct && entropy == o.entropy && terminal == o.terminal;
  }
};

Snapshot Take(const pomcpe::Planner& p) {
  const pomcpe::ParticleCounts& root = p.TEST_root_particles();
  return {p.node_count(), p.root_visits(), root.total(), root.distinct(), root.entropy(),
          p.terminal()};
}

void CheckInvariants(const pomcpe::Planner& p) {
  const pomcpe::ParticleCounts& root = p.TEST_root_particles();
  int64_t total = 0;
  for (const auto& e : root.entries()) {
    Check(e.count > 0, "particle counts positive");
    total += e.count;
  }
  Check(total == root.total(), "particle counts sum to the total");
  Check(std::abs(root.entropy() - root.ComputeEntropy()) <=
            1e-9 * std::max(1.0, root.ComputeEntropy()),
        "maintained entropy equals a recomputation");
  const pomcpe::PlanResult stats = p.Statistics();
  int64_t action_visits = 0;
  for (const auto& a : stats.actions) {
    Check(a.visits >= 0, "visits non-negative");
    Check(std::isfinite(a.q), "Q finite");
    action_visits += a.visits;
  }
  // Under the belief bound each root action also holds one prior visit.
  const int64_t priors = p.options().leaf_value == pomcpe::LeafValue::kBeliefBound
                             ? static_cast<int64_t>(stats.actions.size())
                             : 0;
  Check(action_visits <= p.root_visits() + priors, "root action visits within the root's");
}

// The domains every input chooses from, each built once: the process-wide
// cache (planner/belief_bound_cache.h) then holds each model's belief bound,
// so an input pays for its search, not for a build that never changes.
using Models = std::vector<std::shared_ptr<const pomcpe::Model>>;

const Models& Domains() {
  static const Models* const domains = [] {
    static const char* kSpecs[][2] = {{"tiger", ""},
                                      {"long_hallway", "k1=1,k2=1"},
                                      {"long_hallway", "k1=0,k2=0,start=E"},
                                      {"rocksample", "n=4,k=3"}};
    auto* built = new Models();
    for (const auto& spec : kSpecs) {
      absl::StatusOr<std::unique_ptr<pomcpe::Model>> made = pomcpe::MakeModel(spec[0], spec[1]);
      Check(made.ok(), "built-in domain");
      built->push_back(*std::move(made));
    }
    return built;
  }();
  return *domains;
}

}  // namespace

// Builds each domain's bound before the first input: under the fuzzer's
// instrumentation RockSample's takes longer than libFuzzer's per-input limit.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  for (const auto& model : Domains()) {
    Check(pomcpe::Planner::Create(model, pomcpe::PlannerOptions()).ok(), "planner");
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Input in(data, size);
  const Models& domains = Domains();
  const std::shared_ptr<const pomcpe::Model>& model = domains[in.Byte() % domains.size()];
  pomcpe::PlannerOptions options;
  options.algorithm = in.Byte() % 2 ? pomcpe::Algorithm::kPomcp : pomcpe::Algorithm::kPomcpe;
  options.particles = 1 + in.Byte() % 64;
  options.seed = in.Byte();
  options.max_nodes = 1 + in.Byte() * 8;
  // The default (the bound where these models take it) or rollouts.
  options.leaf_value = in.Byte() % 2 ? pomcpe::LeafValue::kAuto : pomcpe::LeafValue::kRollout;
  absl::StatusOr<std::unique_ptr<pomcpe::Planner>> created =
      pomcpe::Planner::Create(model, options);
  Check(created.ok(), "planner");
  pomcpe::Planner& planner = **created;
  for (int call = 0; call < 64 && !in.empty(); ++call) {
    const uint8_t op = in.Byte() % 4;
    if (op == 0 || op == 1) {  // Plan
      pomcpe::Budget budget;
      budget.simulations = 1 + in.Byte() % 32;
      const Snapshot before = Take(planner);
      absl::StatusOr<pomcpe::PlanResult> r = planner.Plan(budget);
      if (r.ok()) {
        Check(r->simulations == budget.simulations, "a Plan runs its simulations");
        Check(r->best_action >= 0 && r->best_action < model->num_actions(), "best action");
      } else {
        Check(Take(planner) == before, "a failed Plan changes nothing");
      }
    } else if (op == 2) {  // Advance, in range or not
      const int action = static_cast<int8_t>(in.Byte()) % (model->num_actions() + 2);
      const int observation = static_cast<int8_t>(in.Byte()) % (model->num_observations() + 2);
      const Snapshot before = Take(planner);
      absl::Status s = planner.Advance(action, observation);
      if (!s.ok()) Check(Take(planner) == before, "a failed Advance changes nothing");
    } else {  // Belief
      const pomcpe::BeliefSummary b = planner.Belief(1 + in.Byte() % 16);
      Check(b.particles == planner.TEST_root_particles().total(), "belief particles");
      double p = 0;
      for (const auto& e : b.top) p += e.probability;
      Check(p <= 1 + 1e-9, "belief probabilities");
    }
    CheckInvariants(planner);
  }
  return 0;
}
