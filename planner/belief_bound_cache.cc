// Copyright 2026 The pomcpe Authors.

#include "planner/belief_bound_cache.h"

#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "port/mutex.h"

namespace pomcpe {
namespace {

struct Entry {
  std::weak_ptr<const Model> model;
  double gamma;
  std::shared_ptr<const BeliefBound> bound;
};

class Cache {
 public:
  std::shared_ptr<const BeliefBound> Find(const std::shared_ptr<const Model>& model,
                                          double gamma) {
    MutexLock lock(&mu_);
    Prune();
    for (const Entry& e : entries_) {
      if (Same(e, model, gamma)) return e.bound;
    }
    return nullptr;
  }

  // The bound kept for (model, gamma): `bound` unless another caller's was
  // kept first.
  std::shared_ptr<const BeliefBound> Keep(const std::shared_ptr<const Model>& model, double gamma,
                                          std::shared_ptr<const BeliefBound> bound) {
    MutexLock lock(&mu_);
    for (const Entry& e : entries_) {
      if (Same(e, model, gamma)) return e.bound;
    }
    entries_.push_back({model, gamma, bound});
    return bound;
  }

 private:
  static bool Same(const Entry& e, const std::shared_ptr<const Model>& model, double gamma) {
    return e.gamma == gamma && !e.model.owner_before(model) && !model.owner_before(e.model);
  }
  void Prune() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    std::erase_if(entries_, [](const Entry& e) { return e.model.expired(); });
  }

  Mutex mu_;
  // A handful of models per process: a list is enough.
  std::vector<Entry> entries_ ABSL_GUARDED_BY(mu_);
};

Cache& TheCache() {
  static Cache* const cache = new Cache();  // never destroyed: planners may outlive main
  return *cache;
}

}  // namespace

absl::StatusOr<std::shared_ptr<const BeliefBound>> SharedBeliefBound(
    const std::shared_ptr<const Model>& model, double gamma,
    const std::function<absl::Status()>& interrupted) {
  if (std::shared_ptr<const BeliefBound> found = TheCache().Find(model, gamma)) return found;
  absl::StatusOr<std::shared_ptr<const BeliefBound>> built =
      BeliefBound::Build(*model, gamma, BeliefBound::Limits(), interrupted);
  if (!built.ok()) return built.status();
  return TheCache().Keep(model, gamma, *std::move(built));
}

absl::StatusOr<std::shared_ptr<const BeliefBound>> AutomaticBeliefBound(
    const std::shared_ptr<const Model>& model, double gamma,
    const std::function<absl::Status()>& interrupted) {
  if (!model->enumerable() || !(gamma > 0 && gamma < 1)) return nullptr;
  const int64_t states = model->num_states();
  if (states <= 0 || states > kAutomaticBoundMaxStates) return nullptr;
  absl::StatusOr<std::shared_ptr<const BeliefBound>> bound =
      SharedBeliefBound(model, gamma, interrupted);
  if (!bound.ok()) {
    if (interrupted != nullptr && !interrupted().ok()) return bound.status();
    return nullptr;
  }
  // Raised by more than the blind values' own error (they are iterated to
  // 1e-10 of their scale): 1e-6 of the range of discounted returns.
  const double tolerance = 1e-6 * (model->max_reward() - model->min_reward()) / (1.0 - gamma);
  if (!((*bound)->initial_value() > (*bound)->blind_initial_value() + tolerance)) return nullptr;
  return bound;
}

}  // namespace pomcpe
