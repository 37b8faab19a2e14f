// Copyright 2026 The pomcpe Authors.
//
// One tree's search: the engine under Planner (planner/planner.h has the
// algorithm). A simulation from a state s sampled from the root's particles
// goes through four phases, named as in OpenSpiel's algorithms/mcts.cc:
//
//   selection  at an expanded belief node b, ActionSelection::Select picks
//              a (planner/selection.h); the model steps s with a
//              (ModelStep) and the step's next state joins the child
//              (b, a, o) as a particle (Attach), descending into it;
//   expansion  at a leaf, the node gets its action nodes (SearchTree::Expand);
//   evaluation the leaf's value (or, where the tree stops growing at its
//              node limit or its stack depth, the value below it): a
//              rollout or the belief bound, the tree's LeafEvaluator
//              (planner/leaf_evaluator.h);
//   backup     on the way back up each action node on the path counts the
//              visit and the return (CountVisit), and POMCPe's maxDH and
//              offer pass one level up (FinishBackUp, with
//              planner/pomcpe_terms.h).
//
// The single-threaded Simulate recurses through them; the shared-tree search
// (planner/shared_tree.h) runs the same phases, through the public phase
// functions below, in a loop with its lock released around the model's
// step and the leaf's evaluation. Internal to the planner.
//
// Not thread-safe: one caller at a time (the shared-tree search holds its
// lock around every access to the tree).

#ifndef POMCPE_PLANNER_TREE_SEARCH_H_
#define POMCPE_PLANNER_TREE_SEARCH_H_

#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "planner/belief_bound.h"
#include "planner/leaf_evaluator.h"
#include "planner/options.h"
#include "planner/particle_counts.h"
#include "planner/results.h"
#include "planner/search_tree.h"
#include "planner/selection.h"
#include "pomcpe/model.h"

namespace pomcpe {

class TreeSearch {
 public:
  // `options` are validated and resolved (Planner::Create); the root takes
  // options.particles samples of the model's initial distribution. `bound`
  // (may be null) values the leaves (MakeLeafEvaluator).
  TreeSearch(std::shared_ptr<const Model> model, const PlannerOptions& options,
             std::shared_ptr<const BeliefBound> bound = nullptr);

  TreeSearch(const TreeSearch&) = delete;
  TreeSearch& operator=(const TreeSearch&) = delete;

  // Simulations from the root until the budget is spent (Planner::Plan
  // without its checks), on a stack deep enough for the horizon.
  PlanResult Plan(const Budget& budget);

  // Planner::PrepareAdvance / CommitAdvance / Advance for this tree.
  absl::StatusOr<PendingAdvance> PrepareAdvance(int action, const Observation& observation) const;
  absl::StatusOr<PendingAdvance> PrepareAdvance(int action, int observation) const {
    return PrepareAdvance(action, Observation::Index(observation));
  }
  void Commit(PendingAdvance pending);
  absl::Status Advance(int action, const Observation& observation);
  absl::Status Advance(int action, int observation) {
    return Advance(action, Observation::Index(observation));
  }
  // Drops the tree and continues from `particles` and `memory`. Asks the
  // model which particles are terminal before it changes anything, so a
  // model that throws leaves the tree as it was.
  void Restart(const ParticleCounts& particles, uint64_t memory);
  // Drops the tree and continues from `other`'s root belief (a tree whose
  // own particles cannot explain a real step takes another's). Calls no
  // model.
  void RestartFrom(const TreeSearch& other);
  // Drops the tree and keeps the root's belief and the generator: after a
  // search that stopped part-way (the model threw), whose statistics and
  // visit counts no longer agree. Calls no model.
  void DropTree();
  // The generator the next search draws from (a restore sets it).
  void Reseed(const Rng& rng) { rng_ = rng; }

  RootCheckpoint Checkpoint() const;
  BeliefSummary Belief(int top_k) const;
  // The root's statistics and recommendation.
  PlanResult Statistics() const;
  int Recommend(const std::vector<ActionStats>& stats) const {
    return selection_.Recommend(stats, root().particles.entropy());
  }
  TreeView Tree(const TreeQuery& query) const;
  MemoryReport Memory() const;

  bool terminal() const { return terminal_; }
  const PlannerOptions& options() const { return options_; }
  const SearchTree& tree() const { return tree_; }
  const SearchTree::BeliefNode& root() const { return tree_.belief(tree_.root()); }

  // The phases of one simulation, for a search that runs them in an order
  // of its own (the shared-tree search, with its lock released around
  // ModelStep and the leaf's evaluation). Each reads or writes the tree:
  // the caller makes them exclusive, and the Simulate of this class never
  // runs at the same time.

  // The model's step from s with action a, and the rollout memory after it
  // (`memory` is b's). Reads nothing of the tree.
  struct ModelStepResult {
    StepResult step;
    uint64_t child_memory;
  };
  // Where a step's particle went: the child (or -1 at the node limit), the
  // step's shaping reward, and the entropy estimate to pass down.
  struct Attached {
    int32_t child;
    double shaping;
    double h_child;
  };
  // Whether a simulation at `depth` (gamma^depth = gamma_pow) goes on:
  // gamma^depth >= epsilon and depth < max_depth.
  bool Continues(int depth, double gamma_pow) const {
    return gamma_pow >= options_.epsilon && depth < options_.max_depth;
  }
  // H(b) as the selection and the backup read it (0 for POMCP).
  double SelectionEntropy(int32_t b) const {
    return entropy_ ? tree_.belief(b).particles.entropy() : 0.0;
  }
  // The entropy estimate a simulation starts from at the root (entropy
  // shaping's; 0 without it).
  double RootShapingEntropy() const {
    return shaping_ ? tree_.belief(tree_.root()).particles.entropy() : 0.0;
  }
  // Selection at the expanded belief node b at `depth`, whose H(b) is `hb`:
  // seeds b's actions from the evaluator's priors first if b has none yet.
  template <typename Evaluator>
  int SelectAction(const Evaluator& leaves, typename Evaluator::Path& path, int32_t b, int depth,
                   double hb, Rng& rng);
  ModelStepResult ModelStep(State s, uint64_t memory, int a, Rng& rng, int64_t& steps) const;
  Attached Attach(int32_t an, const ModelStepResult& stepped, double h, bool* tree_full);
  // One more visit of b and of its action node `an`, which returned `value`.
  void CountVisit(int32_t b, int32_t an, double value);
  // The rest of the backup of `an` once its Q holds the real return: the
  // tree's value range, and POMCPe's offer to the level above from `below`
  // (the offer of the child's actions) and hb = H(b).
  double FinishBackUp(int32_t b, int32_t an, double below, double hb);
  // The root's statistics, recommendation and node count into `result`.
  void CollectStats(PlanResult* result) const;
  // Calls f(evaluator) with this tree's evaluator as its own type.
  template <typename F>
  decltype(auto) WithEvaluator(F&& f) {
    return std::visit(std::forward<F>(f), leaves_);
  }
  SearchTree& mutable_tree() { return tree_; }
  const std::vector<State>& root_samples() const { return root_samples_; }
  Rng& rng() { return rng_; }
  double gamma() const { return gamma_; }
  // The shared tree's virtual loss, options.virtual_loss * c in units of value.
  double virtual_loss() const { return virtual_loss_; }

  std::vector<RootChild> TEST_RootChildren(int action) const;
  double TEST_RootReductionByDefinition(int action) const;
  double TEST_ValueSpread() const { return ValueSpread(); }

 private:
  using ActionNode = SearchTree::ActionNode;
  using ActionEntropy = SearchTree::ActionEntropy;
  using BeliefNode = SearchTree::BeliefNode;

  // What a simulation returns to the level above: the return, and POMCPe's
  // reduction offered to the action node above.
  struct SimResult {
    double value;
    double offer;
  };

  // Selection, expansion, evaluation and backup from belief node b at
  // `depth` (gamma^depth = gamma_pow); `h` is the entropy estimate of b
  // used by entropy shaping: H(b) once b holds k_threshold particles, else
  // its parent's estimate.
  template <typename Evaluator>
  SimResult Simulate(const Evaluator& leaves, typename Evaluator::Path& path, State s, int32_t b,
                     int depth, double gamma_pow, double h);
  // Simulate on a widened tree (POMCPOW's simulation): the step from s
  // joins a child of (b, a) chosen by observation widening, weighted by the
  // likelihood of that child's observation, and the simulation goes on
  // from a state drawn from the child's weighted belief. Returns the return.
  template <typename Evaluator>
  double SimulateWidened(const Evaluator& leaves, typename Evaluator::Path& path, State s,
                         int32_t b, int depth, double gamma_pow);
  // Observation widening at action node `an` for a step that observed
  // `values` (vector observations) or step.observation: the child the
  // step's particle joins (a new one while the widening allows, else an
  // existing one in proportion to its particles), -1 at the node limit;
  // *created says whether it is new.
  int32_t WidenedChild(int32_t an, const StepResult& step, const double* values,
                       uint64_t child_memory, bool* created);
  // The likelihood of child c's observation after action a reaching `next`.
  double ChildLikelihood(int32_t c, int action, State next) const;
  // Whether b's actions are as Expand left them, to be seeded before the
  // first selection: at most one visit (its expansion; the root is expanded
  // by SetRoot, unvisited) and none of its first action. Cheap: the second
  // test runs only on a node visited at most once. Not at the expansion:
  // most leaves are never visited again, and the priors are most of the
  // belief bound's cost.
  bool Unseeded(int32_t b) const {
    const SearchTree::BeliefNode& node = tree_.belief(b);
    return node.visits <= 1 && tree_.action(node.first_action).visits == 0;
  }
  // The multiplier of c and e: the spread of Q on ValueScale::kTreeRange.
  double SelectionScale() const { return tree_range_ ? ValueSpread() : 1.0; }

  // POMCPe's bookkeeping (planner/pomcpe_terms.h): DH through the gate,
  // shaping from H(b) = h (*h_child is the estimate to pass down), and the
  // backup of maxDH returning the offer to the level above.
  double Reduction(const BeliefNode& b, const ActionNode& a, const ActionEntropy& x,
                   double h) const;
  double Shaping(int32_t child, double h, double* h_child) const;
  double BackUpEntropy(int32_t b, int32_t an, double below, double hb);

  // Plan's search, on the calling thread's stack.
  PlanResult SearchOnThisStack(const Budget& budget);
  // The deepest level a simulation can reach: max_depth, or sooner where
  // gamma^depth falls below epsilon.
  int Horizon() const;
  // Simulate recurses once per tree level. A search no deeper than this runs
  // on the caller's stack (a few hundred bytes a level, under a MiB even in a
  // sanitizer build); a deeper one on a thread of its own with
  // kStackBytesPerLevel a level (planner/deep_stack.h).
  static constexpr int kDepthOnAnyStack = 1000;
  static constexpr size_t kStackBytesPerLevel = 2048;
  // The likelihood of the real `observation` after `action` reaching `next`.
  double Likelihood(int action, const Observation& observation, State next) const;
  void TopUpByLikelihood(int action, const Observation& observation, int64_t target,
                         int64_t candidates, Rng& rng, ParticleCounts& particles) const;
  // INVALID_ARGUMENT unless `observation` is one of the model's: an index
  // in range, or observation_dimensions() finite values.
  absl::Status CheckObservation(const Observation& observation) const;
  // The non-terminal particles of `particles`, flat: what a search samples
  // its simulations' start states from.
  std::vector<State> LiveSamples(const ParticleCounts& particles) const;
  // tree_.SetRoot, the root's flat samples, and the evaluator's root. Calls
  // no model: every call into the model a new root needs is made before.
  void InstallRoot(int32_t child, ParticleCounts particles, uint64_t memory,
                   std::vector<State> samples);

  std::shared_ptr<const Model> model_;
  PlannerOptions options_;
  ActionSelection selection_;
  bool entropy_ = false;            // POMCPe bookkeeping on
  bool rollout_knowledge_ = false;  // the model keeps rollout memory
  bool widened_ = false;            // observation progressive widening on
  int observation_dimensions_ = 0;  // the model's, 0 for indexed observations
  // The widened step's observation, written by the model (one search
  // thread per tree, so one buffer serves every level of a simulation:
  // each level reads it before it recurses).
  std::vector<double> observation_buffer_;
  // What a reduction is worth one level up: entropy_discount, times gamma
  // with entropy_gamma_discount.
  double offer_per_level_ = 0.0;
  bool shaping_ = false;  // POMCPe with options_.shaping > 0
  double gamma_;
  Rng rng_;
  SearchTree tree_;
  std::vector<State> root_samples_;  // the root's non-terminal particles, flat
  LeafEvaluator leaves_;
  bool terminal_ = false;
  // Per Plan call.
  int max_depth_seen_ = 0;
  // The deepest tree level a simulation descends to on this search's stack.
  int tree_depth_limit_ = 0;
  int64_t steps_ = 0;
  bool tree_full_ = false;
  double virtual_loss_ = 0.0;  // options_.virtual_loss * c, in units of value
  // ValueScale::kTreeRange: the smallest and largest Q backed up since the
  // tree began (Restart, or an Advance that keeps none of it); c and e are
  // multiples of their difference.
  bool tree_range_ = false;
  double reward_range_ = 0.0;
  double q_min_ = std::numeric_limits<double>::infinity();
  double q_max_ = -std::numeric_limits<double>::infinity();
  void ForgetValueRange() {
    q_min_ = std::numeric_limits<double>::infinity();
    q_max_ = -std::numeric_limits<double>::infinity();
  }
  void NoteValue(double q) {
    if (q < q_min_) q_min_ = q;
    if (q > q_max_) q_max_ = q;
  }
  // What c and e multiply on the tree's range: its spread of Q, or the
  // reward range until two values differ.
  double ValueSpread() const { return q_max_ > q_min_ ? q_max_ - q_min_ : reward_range_; }
};

template <typename Evaluator>
int TreeSearch::SelectAction(const Evaluator& leaves, typename Evaluator::Path& path, int32_t b,
                             int depth, double hb, Rng& rng) {
  if constexpr (Evaluator::kPriors) {
    if (Unseeded(b) && leaves.PriorsAt(path, depth)) {
      const int32_t first = tree_.belief(b).first_action;
      for (int i = 0; i < model_->num_actions(); ++i) {
        // One visit whose particle went nowhere.
        ActionNode& a = tree_.action(first + i);
        a.q = leaves.Prior(path, depth, i);
        a.visits = 1;
        a.unplaced = 1;
        a.explore = 1.0;
      }
    }
  }
  return selection_.Select(tree_, b, hb, SelectionScale(), rng);
}

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_TREE_SEARCH_H_
