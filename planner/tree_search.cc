// Copyright 2026 The pomcpe Authors.

#include "planner/tree_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "planner/budget_loop.h"
#include "planner/deep_stack.h"
#include "planner/entropy.h"
#include "planner/pomcpe_terms.h"

namespace pomcpe {

TreeSearch::TreeSearch(std::shared_ptr<const Model> model, const PlannerOptions& options,
                       std::shared_ptr<const BeliefBound> bound)
    : model_(std::move(model)),
      options_(options),
      selection_(options),
      entropy_(TracksEntropy(options)),
      rollout_knowledge_(model_->has_rollout_policy()),
      widened_(WidensObservations(options)),
      observation_dimensions_(model_->observation_dimensions()),
      observation_buffer_(static_cast<size_t>(std::max(observation_dimensions_, 1))),
      gamma_(options.gamma),
      rng_(options.seed),
      tree_(model_->num_actions(), entropy_, widened_, observation_dimensions_),
      leaves_(MakeLeafEvaluator(*model_, options, std::move(bound))) {
  shaping_ = entropy_ && options_.shaping > 0;
  tree_range_ = options_.value_scale == ValueScale::kTreeRange;
  reward_range_ = model_->max_reward() - model_->min_reward();
  virtual_loss_ = options_.virtual_loss * options_.c * (tree_range_ ? reward_range_ : 1.0);
  offer_per_level_ = options_.entropy_discount * (options_.entropy_gamma_discount ? gamma_ : 1.0);
  ParticleCounts initial;
  for (int i = 0; i < options_.particles; ++i) {
    initial.Add(model_->SampleInitialState(rng_), /*track_entropy=*/false);
  }
  std::vector<State> live = LiveSamples(initial);
  InstallRoot(0, std::move(initial), model_->InitialMemory(), std::move(live));
}

TreeSearch::ModelStepResult TreeSearch::ModelStep(State s, uint64_t memory, int a, Rng& rng,
                                                  int64_t& steps) const {
  const StepResult step = model_->Step(s, a, rng);
  ++steps;
  return {step, rollout_knowledge_ ? model_->UpdateMemory(memory, a, step.observation) : 0};
}

TreeSearch::Attached TreeSearch::Attach(int32_t an, const ModelStepResult& stepped, double h,
                                        bool* tree_full) {
  Attached out;
  out.child = tree_.AddToChild(an, stepped.step, stepped.child_memory, options_.max_nodes,
                               tree_full);
  out.shaping = Shaping(out.child, h, &out.h_child);
  return out;
}

void TreeSearch::CountVisit(int32_t b, int32_t an, double value) {
  ActionNode& action = tree_.action(an);
  ++tree_.belief(b).visits;
  ++action.visits;
  action.q += (value - action.q) / static_cast<double>(action.visits);
  action.explore = InvSqrt(action.visits);
}

double TreeSearch::FinishBackUp(int32_t b, int32_t an, double below, double hb) {
  if (tree_range_) NoteValue(tree_.action(an).q);
  return entropy_ ? BackUpEntropy(b, an, below, hb) : 0.0;
}

template <typename Evaluator>
TreeSearch::SimResult TreeSearch::Simulate(const Evaluator& leaves, typename Evaluator::Path& path,
                                           State s, int32_t b, int depth, double gamma_pow,
                                           double h) {
  if (!Continues(depth, gamma_pow)) return {0.0, 0.0};
  max_depth_seen_ = std::max(max_depth_seen_, depth);
  if (tree_.belief(b).first_action < 0) {  // expansion, then the leaf's value
    tree_.Expand(b);
    ++tree_.belief(b).visits;
    return {leaves.Value(path, depth, s, tree_.belief(b).memory, gamma_pow, rng_, steps_), 0.0};
  }

  // Selection. H(b) is fixed while this simulation is below b (its particle
  // went in before): read once for the selection and the backup.
  const double hb = SelectionEntropy(b);
  const int a = SelectAction(leaves, path, b, depth, hb, rng_);
  const int32_t an = tree_.belief(b).first_action + a;
  const ModelStepResult stepped = ModelStep(s, tree_.belief(b).memory, a, rng_, steps_);
  const Attached at = Attach(an, stepped, h, &tree_full_);

  double future = 0.0, below = 0.0;
  if (!stepped.step.terminal) {
    const double next_pow = gamma_pow * gamma_;
    leaves.Follow(path, depth, a, stepped.step.observation);
    if (at.child >= 0 && depth + 1 < tree_depth_limit_) {
      const SimResult sub =
          Simulate(leaves, path, stepped.step.next, at.child, depth + 1, next_pow, at.h_child);
      future = sub.value;
      below = sub.offer;
    } else {  // the tree stops growing here: the value below it
      future = leaves.Value(path, depth + 1, stepped.step.next, stepped.child_memory, next_pow,
                            rng_, steps_);
    }
  }

  // Backup.
  const double value = stepped.step.reward + at.shaping + gamma_ * future;
  CountVisit(b, an, value);
  return {value, FinishBackUp(b, an, below, hb)};
}

double TreeSearch::ChildLikelihood(int32_t c, int action, State next) const {
  const BeliefNode& child = tree_.belief(c);
  return observation_dimensions_ > 0
             ? model_->ObservationDensity(next, action, tree_.observation_values(child))
             : model_->ObservationProbability(next, action, child.observation);
}

int32_t TreeSearch::WidenedChild(int32_t an, const StepResult& step, const double* values,
                                 uint64_t child_memory, bool* created) {
  *created = false;
  const ActionNode& a = tree_.action(an);
  const int children = tree_.ChildCount(a);
  const double allowed =
      options_.k_observation *
      std::pow(static_cast<double>(a.visits), options_.alpha_observation);
  if (children == 0 || children <= allowed) {
    // An indexed observation the node already has is that child (POMCPOW's
    // "o not in C(ha)" test); a vector one is new with probability 1.
    const int32_t known =
        observation_dimensions_ > 0 ? -1 : tree_.FindChild(a, step.observation);
    if (known >= 0) return known;
    const int32_t child = tree_.AddWidenedChild(an, step.observation, values, child_memory,
                                                options_.max_nodes, &tree_full_);
    *created = child >= 0;
    if (child >= 0 || children == 0) return child;
  }
  // An existing child, in proportion to the particles each holds (how often
  // simulations went into it: POMCPOW's M(hao)).
  int64_t total = 0;
  for (int32_t c = a.first_child; c >= 0; c = tree_.belief(c).next_sibling) {
    total += tree_.weighted(c).size() + 1;
  }
  int64_t point = static_cast<int64_t>(rng_.UniformDouble() * static_cast<double>(total));
  for (int32_t c = a.first_child; c >= 0; c = tree_.belief(c).next_sibling) {
    point -= tree_.weighted(c).size() + 1;
    if (point < 0 || tree_.belief(c).next_sibling < 0) return c;
  }
  return -1;  // not reached: the node has children
}

template <typename Evaluator>
double TreeSearch::SimulateWidened(const Evaluator& leaves, typename Evaluator::Path& path,
                                   State s, int32_t b, int depth, double gamma_pow) {
  if (!Continues(depth, gamma_pow)) return 0.0;
  max_depth_seen_ = std::max(max_depth_seen_, depth);
  if (tree_.belief(b).first_action < 0) {  // expansion, then the leaf's value
    tree_.Expand(b);
    ++tree_.belief(b).visits;
    return leaves.Value(path, depth, s, tree_.belief(b).memory, gamma_pow, rng_, steps_);
  }

  const int a = SelectAction(leaves, path, b, depth, 0.0, rng_);
  const int32_t an = tree_.belief(b).first_action + a;
  double* values = observation_buffer_.data();
  const StepResult step = model_->StepObserving(s, a, rng_, values);
  ++steps_;
  const uint64_t child_memory =
      rollout_knowledge_ ? model_->UpdateMemory(tree_.belief(b).memory, a, step.observation) : 0;
  bool created = false;
  const int32_t child = WidenedChild(an, step, values, child_memory, &created);

  double value = step.reward;
  const double next_pow = gamma_pow * gamma_;
  if (child < 0) {  // the node limit: the value below, from the step's state
    if (!step.terminal) {
      value += gamma_ * leaves.Value(path, depth + 1, step.next, child_memory, next_pow, rng_,
                                     steps_);
    }
  } else {
    WeightedBelief& belief = tree_.weighted(child);
    belief.Add(step.next, step.reward, step.terminal, ChildLikelihood(child, a, step.next));
    // A new child goes on from the step's own state, which its observation
    // came from; a known one from a state drawn from its weighted belief,
    // with the reward that led there.
    State next = step.next;
    bool terminal = step.terminal;
    if (!created) {
      const WeightedBelief::Particle& drawn = belief.Sample(rng_);
      next = drawn.state;
      terminal = drawn.terminal;
      value = drawn.reward;
    }
    if (!terminal) {
      const double future =
          depth + 1 < tree_depth_limit_
              ? SimulateWidened(leaves, path, next, child, depth + 1, next_pow)
              : leaves.Value(path, depth + 1, next, tree_.belief(child).memory, next_pow, rng_,
                             steps_);
      value += gamma_ * future;
    }
  }
  CountVisit(b, an, value);
  FinishBackUp(b, an, 0.0, 0.0);
  return value;
}

void TreeSearch::CollectStats(PlanResult* result) const {
  const BeliefNode& root = tree_.belief(tree_.root());
  result->actions.clear();
  for (int i = 0; i < model_->num_actions(); ++i) {
    const ActionNode& a = tree_.action(root.first_action + i);
    const ActionEntropy* x = entropy_ ? &tree_.entropy_of(root.first_action + i) : nullptr;
    const double dh = x != nullptr ? Reduction(root, a, *x, root.particles.entropy()) : 0.0;
    result->actions.push_back(ActionStats{i, a.visits, a.q, dh, x != nullptr ? x->max_dh : 0.0});
  }
  result->best_action = selection_.Recommend(result->actions, root.particles.entropy());
  result->nodes = tree_.belief_count();
}

RootCheckpoint TreeSearch::Checkpoint() const {
  return CheckpointOf(root().particles, root().memory, rng_);
}

void TreeSearch::Restart(const ParticleCounts& particles, uint64_t memory) {
  std::vector<State> live = LiveSamples(particles);
  tree_.Clear();
  ForgetValueRange();
  InstallRoot(0, particles, memory, std::move(live));
}

void TreeSearch::RestartFrom(const TreeSearch& other) {
  const BeliefNode& root = other.root();
  ParticleCounts particles = root.particles;
  tree_.Clear();
  ForgetValueRange();
  InstallRoot(0, std::move(particles), root.memory, other.root_samples_);
}

void TreeSearch::DropTree() {
  ParticleCounts particles = root().particles;
  const uint64_t memory = root().memory;
  std::vector<State> live = std::move(root_samples_);
  tree_.Clear();
  ForgetValueRange();
  InstallRoot(0, std::move(particles), memory, std::move(live));
}

PlanResult TreeSearch::Statistics() const {
  PlanResult result;
  CollectStats(&result);
  return result;
}

int TreeSearch::Horizon() const {
  // gamma^depth < epsilon ends a simulation before max_depth when gamma < 1.
  if (gamma_ < 1.0) {
    const double levels = std::ceil(std::log(options_.epsilon) / std::log(gamma_));
    if (levels < options_.max_depth) return static_cast<int>(levels) + 1;
  }
  return options_.max_depth;
}

PlanResult TreeSearch::Plan(const Budget& budget) {
  const int horizon = Horizon();
  tree_depth_limit_ = horizon;
  if (horizon <= kDepthOnAnyStack) return SearchOnThisStack(budget);
  PlanResult result;
  const size_t stack = static_cast<size_t>(horizon) * kStackBytesPerLevel + (size_t{1} << 20);
  if (RunOnStack(stack, [&] { result = SearchOnThisStack(budget); })) return result;
  // No thread for the deep stack: the tree grows no deeper than any stack
  // holds, and simulations roll out below it, as at the node limit.
  tree_depth_limit_ = kDepthOnAnyStack;
  return SearchOnThisStack(budget);
}

PlanResult TreeSearch::SearchOnThisStack(const Budget& budget) {
  const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  max_depth_seen_ = 0;
  steps_ = 0;
  tree_full_ = false;
  PlanResult result;
  const uint32_t n = static_cast<uint32_t>(root_samples_.size());
  WithEvaluator([&](const auto& leaves) {
    typename std::decay_t<decltype(leaves)>::Path path;
    result.simulations = RunWithinBudget(
        budget, start,
        [&] {
          const State s = root_samples_[rng_.Uniform(n)];
          if (widened_) {
            SimulateWidened(leaves, path, s, tree_.root(), 0, 1.0);
          } else {
            Simulate(leaves, path, s, tree_.root(), 0, 1.0, RootShapingEntropy());
          }
          return true;
        },
        &result.stopped_early);
  });
  result.elapsed = absl::FromChrono(std::chrono::steady_clock::now() - start);
  result.max_depth = max_depth_seen_;
  result.model_steps = steps_;
  result.tree_full = tree_full_;
  CollectStats(&result);
  return result;
}

std::vector<State> TreeSearch::LiveSamples(const ParticleCounts& particles) const {
  std::vector<State> live;
  for (const ParticleCounts::Entry& e : particles.entries()) {
    if (model_->IsTerminal(e.state)) continue;
    live.insert(live.end(), static_cast<size_t>(e.count), e.state);
  }
  return live;
}

void TreeSearch::InstallRoot(int32_t child, ParticleCounts particles, uint64_t memory,
                             std::vector<State> samples) {
  tree_.SetRoot(child, std::move(particles), memory);
  root_samples_ = std::move(samples);
  terminal_ = root_samples_.empty();
  WithEvaluator([&](auto& leaves) { leaves.SetRoot(root_samples_); });
}

double TreeSearch::Likelihood(int action, const Observation& observation, State next) const {
  return observation_dimensions_ > 0
             ? model_->ObservationDensity(next, action, observation.values.data())
             : model_->ObservationProbability(next, action, observation.index);
}

// Importance resampling: `candidates` steps from the old root's particles,
// each next state weighted by the likelihood of the real observation, and
// the missing particles drawn from them in proportion (systematic
// resampling, one uniform draw). An observation of likelihood 0 everywhere
// adds nothing, which PrepareAdvance reports as impossible.
void TreeSearch::TopUpByLikelihood(int action, const Observation& observation, int64_t target,
                                   int64_t candidates, Rng& rng, ParticleCounts& particles) const {
  std::vector<State> next;
  std::vector<double> cumulative;
  next.reserve(static_cast<size_t>(candidates));
  cumulative.reserve(static_cast<size_t>(candidates));
  const uint32_t n = static_cast<uint32_t>(root_samples_.size());
  double total = 0;
  for (int64_t t = 0; t < candidates; ++t) {
    const StepResult r = model_->Step(root_samples_[rng.Uniform(n)], action, rng);
    const double w = Likelihood(action, observation, r.next);
    if (!(w > 0) || !std::isfinite(w)) continue;
    total += w;
    next.push_back(r.next);
    cumulative.push_back(total);
  }
  if (next.empty() || !std::isfinite(total)) return;
  const int64_t need = target - particles.total();
  const double step = total / static_cast<double>(need);
  double point = rng.UniformDouble() * step;
  size_t i = 0;
  for (int64_t k = 0; k < need; ++k, point += step) {
    while (i + 1 < next.size() && cumulative[i] <= point) ++i;
    particles.Add(next[i], /*track_entropy=*/false);
  }
}

absl::Status TreeSearch::CheckObservation(const Observation& observation) const {
  if (observation_dimensions_ > 0) {
    if (static_cast<int>(observation.values.size()) != observation_dimensions_) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the observation must be ", observation_dimensions_, " values, got ",
          observation.values.size()));
    }
    for (size_t i = 0; i < observation.values.size(); ++i) {
      if (!std::isfinite(observation.values[i])) {
        return absl::InvalidArgumentError(absl::StrCat(
            "the observation's value ", i, " must be finite, got ", observation.values[i]));
      }
    }
    return absl::OkStatus();
  }
  if (!observation.values.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "this model's observations are indices, not values (got ", observation.values.size(),
        " values)"));
  }
  if (observation.index < 0 || observation.index >= model_->num_observations()) {
    return absl::InvalidArgumentError(absl::StrCat("observation ", observation.index,
                                                   " out of range [0, ",
                                                   model_->num_observations(), ")"));
  }
  return absl::OkStatus();
}

absl::StatusOr<PendingAdvance> TreeSearch::PrepareAdvance(int action,
                                                          const Observation& observation) const {
  if (action < 0 || action >= model_->num_actions()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "action ", action, " out of range [0, ", model_->num_actions(), ")"));
  }
  if (absl::Status s = CheckObservation(observation); !s.ok()) return s;
  if (terminal_) {
    return absl::FailedPreconditionError("the episode has ended: every particle is terminal");
  }
  const BeliefNode& root = tree_.belief(tree_.root());
  PendingAdvance pending;
  pending.action = action;
  pending.observation = observation;
  // A widened tree's children hold weighted beliefs of observations the
  // real one is not (a vector observation never recurs): the new root is
  // the old one's particles stepped and resampled by the real
  // observation's likelihood, and the tree starts again.
  pending.child =
      widened_ ? -1
               : tree_.FindChild(tree_.action(root.first_action + action), observation.index);
  ParticleCounts& particles = pending.particles;
  if (pending.child >= 0) particles = tree_.belief(pending.child).particles;

  // Works on a copy of the generator: until CommitAdvance nothing changes.
  Rng rng = rng_;
  // A widened tree keeps no child's particles, so its new root is all
  // top-up: at least one particle even with min_particles 0.
  const int64_t target = std::max<int64_t>(options_.min_particles, widened_ ? 1 : 0);
  if (particles.total() < target) {
    const int64_t tries = (target - particles.total()) * options_.topup_tries_per_particle;
    if (model_->has_observation_probability()) {
      TopUpByLikelihood(action, observation, target, tries, rng, particles);
    } else {
      const uint32_t n = static_cast<uint32_t>(root_samples_.size());
      for (int64_t t = 0; t < tries && particles.total() < target; ++t) {
        const State s = root_samples_[rng.Uniform(n)];
        const StepResult r = model_->Step(s, action, rng);
        if (r.observation == observation.index) particles.Add(r.next, /*track_entropy=*/false);
      }
    }
  }
  if (particles.total() == 0) {
    const std::string seen =
        observation_dimensions_ > 0
            ? absl::StrCat("observation (", absl::StrJoin(observation.values, ", "), ")")
            : absl::StrCat("observation ", model_->ObservationName(observation.index), " (",
                           observation.index, ")");
    return absl::FailedPreconditionError(absl::StrCat(
        seen, " is not possible after action ", model_->ActionName(action), " (", action,
        ") from the current belief"));
  }
  pending.rng = rng;
  pending.memory = pending.child >= 0
                       ? tree_.belief(pending.child).memory
                       : model_->UpdateMemory(root.memory, action, observation.index);
  pending.live = LiveSamples(particles);
  pending.terminal = pending.live.empty();
  return pending;
}

void TreeSearch::Commit(PendingAdvance pending) {
  rng_ = pending.rng;
  if (pending.child >= 0) {
    InstallRoot(pending.child, std::move(pending.particles), pending.memory,
                std::move(pending.live));
  } else {
    // Nothing of the tree is kept: a new tree, as Restart begins one.
    tree_.Clear();
    ForgetValueRange();
    InstallRoot(0, std::move(pending.particles), pending.memory, std::move(pending.live));
  }
}

absl::Status TreeSearch::Advance(int action, const Observation& observation) {
  absl::StatusOr<PendingAdvance> pending = PrepareAdvance(action, observation);
  if (!pending.ok()) return pending.status();
  Commit(*std::move(pending));
  return absl::OkStatus();
}

BeliefSummary TreeSearch::Belief(int top_k) const {
  const ParticleCounts& p = tree_.belief(tree_.root()).particles;
  return SummarizeBelief(*model_, p, p.entropy(), top_k);
}

std::vector<RootChild> TreeSearch::TEST_RootChildren(int action) const {
  std::vector<RootChild> out;
  const ActionNode& a = tree_.action(tree_.belief(tree_.root()).first_action + action);
  for (int32_t c = a.first_child; c >= 0; c = tree_.belief(c).next_sibling) {
    const BeliefNode& child = tree_.belief(c);
    out.push_back({child.observation, child.visits, &child.particles});
  }
  return out;
}

double TreeSearch::TEST_RootReductionByDefinition(int action) const {
  double weighted = 0;
  int64_t n = 0;
  for (const RootChild& c : TEST_RootChildren(action)) {
    weighted += static_cast<double>(c.particles->total()) * c.particles->ComputeEntropy();
    n += c.particles->total();
  }
  if (n == 0) return 0;
  return tree_.belief(tree_.root()).particles.ComputeEntropy() - weighted / static_cast<double>(n);
}

MemoryReport TreeSearch::Memory() const {
  MemoryReport r;
  const SearchTree::Storage storage = tree_.Measure();
  r.belief_nodes = storage.belief_nodes;
  r.action_nodes = storage.action_nodes;
  r.belief_node_bytes = sizeof(BeliefNode);
  r.action_node_bytes = sizeof(ActionNode) + (entropy_ ? sizeof(ActionEntropy) : 0);
  r.node_storage_bytes = storage.node_storage_bytes;
  r.stored_particles = storage.stored_particles;
  r.particle_heap_bytes = storage.particle_heap_bytes;
  r.root_sample_bytes = root_samples_.capacity() * sizeof(State);
  return r;
}

}  // namespace pomcpe
