// Copyright 2026 The pomcpe Authors.
//
// POMCP and POMCPe: online Monte-Carlo planning in POMDPs.
//
// POMCP (Silver & Veness, "Monte-Carlo Planning in Large POMDPs", NeurIPS
// 2010) grows a search tree of alternating belief nodes b (one per
// action-observation history) and action nodes (b, a) by simulations from
// states sampled from the root's particles. In a belief node it picks
//
//     a* = argmax_a  Q(b,a) + c sqrt(log N(b) / N(b,a))            (UCB1)
//
// (untried actions first, ties at random), steps the generative model, and
// descends into the child for the observation. A new leaf gets its action
// nodes and the value of a rollout. Every belief node below the root on the
// path receives the simulated state as a particle, so each node's particle
// multiset approximates its belief. After a real step (a, o) the child
// (a, o) becomes the root with its subtree; if it holds too few particles it
// is topped up by rejection sampling.
//
// POMCPe (Pokharel, "Increasing the Value of Information During Planning in
// Uncertain Environments", Oberlin honors thesis) adds an entropy-reduction
// bonus that makes information-gathering actions visible to the search:
//
//     a* = argmax_a  Q(b,a) + c sqrt(log N(b) / N(b,a))
//                           + e (DH(b,a) + maxDH(b,a)) / sqrt(log(N(b,a) + 1))
//
//   H(b)      entropy of b's particle multiset, updated in O(1) per particle
//             (Proposition 1; planner/entropy.h);
//   DH(b,a)   = H(b) - sum_i (n_i / n_a) H(b_i) over the children b_i of
//             (b, a): the one-step reduction, O(1) from a maintained
//             sum_i n_i H(b_i);
//   maxDH     the largest DH offered from the action nodes below (b, a),
//             once their children hold K_threshold particles, each
//             multiplied by lambda^d at d levels below (entropy_discount).
//
// By default (PlannerOptions::entropy_cap) DH + maxDH counts at most H(b):
// the reductions found below b also count entropy that the path's own noisy
// steps created, and without the cap a belief that is certain earns a bonus
// for losing and regaining certainty (docs/decisions/0016).
//
// c and e are in units of return (PlannerOptions::value_scale absolute, the
// default: c the one-step reward range, as Silver & Veness set it), or
// multiples of the spread of Q over the tree's action nodes (tree_range, as
// MuZero normalises Q): argmax of the score is then the same for rewards of
// any scale, and c = 1 means "the spread of values seen so far".
//
// log(N(b,a) + 1) replaces the thesis's log N(b,a), which is 0 at
// N(b,a) = 1. With e = 0 POMCPe builds the same tree and picks the same
// actions as POMCP. The thesis's form, measured as written, locks the root
// onto the first action whose subtree finds a reduction and recommends among
// barely-visited actions; PlannerOptions offers the variants measured in
// docs/pomcpe.md (decay of the entropy term, a noise gate on DH, distance
// discounts, recommendation by visits), and ApplyVariant names the sets.
//
// Observation widening (PlannerOptions::k_observation; on by default for a
// model with vector observations), after POMCPOW (Sunberg & Kochenderfer,
// "Online Algorithms for POMDPs with Continuous State, Action, and
// Observation Spaces", ICAPS 2018). Where observations are real vectors
// (or too many to meet one twice) an action node would get a new child at
// every visit and no simulation would ever go below depth one. Instead
// (b, a), visited N times, gets a new observation child only while
//
//     children(b, a) <= k_o N^alpha_o;
//
// otherwise the step's particle joins an existing child, chosen in
// proportion to the particles it holds, with the weight Z(o_child | s, a,
// s') that the model's observation likelihood gives that child's
// observation; the simulation goes on from a state drawn from the child's
// weighted particles (planner/weighted_belief.h). A real step then keeps
// no subtree: the new root is the old root's particles stepped with the
// action and resampled by the real observation's likelihood. POMCPe's
// entropy term is not yet defined on weighted particles: widening searches
// as POMCP (e = 0; a positive e is refused). docs/decisions/0022 has the
// measurements behind the defaults.
//
// Reproducibility: a Planner draws all randomness from one generator seeded by
// PlannerOptions::seed; with a simulation-count budget its results are the
// same bit for bit on every run.
//
// A model is its user's code and may throw. Create, Plan, PrepareAdvance,
// Advance and Restore turn a C++ exception from it, on any of the search's
// threads, into INTERNAL (port/model_fault.h: the exception's type and
// what(), marked as a model fault) and leave the planner as the call found
// it, except that a Plan's tree is dropped (the root's belief, the step
// and the generator stay). CommitAdvance calls no model, and DiscardTree
// cannot fail.
// Belief and Tree name states with the model's names and change nothing:
// what the model throws there goes through to the caller.
//
// Thread safety: a Planner is not thread-safe; one caller at a time. Budget's
// `cancel` flag may be set from any thread.

#ifndef POMCPE_PLANNER_PLANNER_H_
#define POMCPE_PLANNER_PLANNER_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "pomcpe/model.h"
#include "planner/options.h"
#include "planner/particle_counts.h"
#include "planner/results.h"

namespace pomcpe {

class Search;  // the engine behind the facade (planner/search.h)

// c when PlannerOptions::c is NaN: the model's one-step reward range
// R = max_reward - min_reward (Silver & Veness set c from the reward range),
// or 1 on ValueScale::kTreeRange. The grid behind this and the next rule is
// in docs/pomcpe.md.
double DefaultExploration(const Model& model, ValueScale scale = ValueScale::kAbsolute);
// e when PlannerOptions::e is NaN, for the resolved leaf value `leaf`
// (never LeafValue::kAuto): 0 with the belief bound's leaves, whose values
// already say what information is worth (POMCPe then searches as POMCP;
// docs/decisions/0014 has the measurements); with rollouts R / 4
// (docs/pomcpe.md), or 0.25 on ValueScale::kTreeRange.
double DefaultEntropyWeight(const Model& model, ValueScale scale = ValueScale::kAbsolute,
                            LeafValue leaf = LeafValue::kRollout);

// What Recommendation::kAuto resolves to: argmax Q for POMCP, and for
// POMCPe with leaves valued by the belief bound; argmax visits for POMCPe
// with rollouts (decisions/0008 and 0013 say why). `leaf` is the resolved
// choice, never LeafValue::kAuto (Planner::options() holds it).
Recommendation DefaultRecommendation(Algorithm algorithm, LeafValue leaf);

class Planner {
 public:
  // Validates `options` (INVALID_ARGUMENT naming the bad field), resolves
  // NaN defaults, and samples the root's particles from the model's initial
  // distribution. `model` must outlive nothing: the planner shares it.
  // With LeafValue::kBeliefBound the bound is built here (up to about a
  // second; planner/belief_bound_cache.h: once per model and discount while
  // the model lives); `interrupted` (may be empty) is asked as it goes and
  // its first non-OK status is returned.
  static absl::StatusOr<std::unique_ptr<Planner>> Create(
      std::shared_ptr<const Model> model, const PlannerOptions& options,
      const std::function<absl::Status()>& interrupted = nullptr);

  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;
  ~Planner();

  // Runs simulations from the current root until the budget is spent, the
  // deadline passes or `cancel` is set; at least one simulation always runs,
  // so best_action is always valid on success. The tree persists across
  // calls: a second Plan continues the same search.
  // INVALID_ARGUMENT for a budget without any positive limit;
  // FAILED_PRECONDITION when the episode has ended (terminal()).
  absl::StatusOr<PlanResult> Plan(const Budget& budget);

  // Moves the root to the child (action, observation), keeping its subtree
  // and freeing the rest, and tops it up to min_particles from the old
  // root: by rejection sampling (steps whose observation is the real one),
  // or, for a model that gives its observation likelihood, by importance
  // resampling (steps weighted by the likelihood of the real observation).
  // INVALID_ARGUMENT for an index out of range;
  // FAILED_PRECONDITION when the episode has ended, or when no particle
  // consistent with the observation can be produced ("observation o is not
  // possible after action a"). On any error the planner is left exactly as it
  // was: same tree, same particles, same random state.
  absl::Status Advance(int action, int observation) {
    return Advance(action, Observation::Index(observation));
  }
  // For a model with vector observations (or an index in an Observation):
  // the same, where a widened tree keeps no subtree (the real observation
  // is none the tree holds) and the new root is the old root's particles
  // stepped with `action`, weighted by the observation's likelihood and
  // resampled to min_particles (importance resampling, as above).
  // INVALID_ARGUMENT for the wrong number of values or a value not finite.
  absl::Status Advance(int action, const Observation& observation);

  // Advance in two halves, for a caller that must make the step durable
  // before it happens (a session store): PrepareAdvance does all the work
  // that can fail and changes nothing; CommitAdvance applies it and cannot
  // fail. Advance(a, o) is CommitAdvance(PrepareAdvance(a, o)).
  absl::StatusOr<PendingAdvance> PrepareAdvance(int action, const Observation& observation) const;
  absl::StatusOr<PendingAdvance> PrepareAdvance(int action, int observation) const {
    return PrepareAdvance(action, Observation::Index(observation));
  }
  void CommitAdvance(PendingAdvance pending);

  // The state without the tree (RootCheckpoint).
  RootCheckpoint Checkpoint() const;
  // Drops the tree and continues from `checkpoint`: the root takes its
  // particles (in their order, so that searches sample them alike) and
  // memory, the generator its state. With search_threads > 1 the other trees
  // (or threads) take the same particles and generators derived from the
  // seed and `stream`, so a restore is reproducible too. INVALID_ARGUMENT,
  // planner unchanged, for a checkpoint this model cannot have made: no
  // particles, a count below 1, a repeated or invalid state
  // (Model::IsValidState), more than 10^7 particles, an all-zero generator.
  absl::Status Restore(const RootCheckpoint& checkpoint, uint64_t stream);
  // Restore(Checkpoint(), stream): what a session restored from a store is.
  void DiscardTree(uint64_t stream);

  // The root belief: entropy, particle count and the `top_k` most probable
  // states.
  BeliefSummary Belief(int top_k = 10) const;

  // The current statistics of the root's actions, as Plan reports them.
  PlanResult Statistics() const;

  // The top of the search tree, for a person to look at (TreeQuery says
  // which part). With search_threads > 1, the first tree.
  TreeView Tree(const TreeQuery& query) const;

  // True when every root particle is terminal: the episode is over.
  bool terminal() const;

  const PlannerOptions& options() const { return options_; }
  const Model& model() const { return *model_; }
  // Belief nodes, over every tree with search_threads > 1.
  int64_t node_count() const;
  // Visits of the root belief node (all simulations since it became root).
  int64_t root_visits() const;
  // Where the search's bytes are, over every tree.
  MemoryReport Memory() const;

  // For tests only: the root's particle multiset and one root action's
  // children (of the first tree).
  const ParticleCounts& TEST_root_particles() const;
  std::vector<RootChild> TEST_RootChildren(int action) const;
  // DH(b, a) of a root action computed from its definition, O(children).
  double TEST_RootReductionByDefinition(int action) const;
  // What c and e multiply on ValueScale::kTreeRange (the first tree's).
  double TEST_ValueSpread() const;

 private:
  Planner(std::shared_ptr<const Model> model, const PlannerOptions& options,
          std::unique_ptr<Search> search);
  // Restore after its cheap checks; may throw what the model does.
  absl::Status RestoreChecked(const RootCheckpoint& checkpoint, uint64_t stream);
  // Create once `model` is known to be there; may throw what the model does.
  static absl::StatusOr<std::unique_ptr<Planner>> CreateForModel(
      std::shared_ptr<const Model> model, const PlannerOptions& options,
      const std::function<absl::Status()>& interrupted);

  std::shared_ptr<const Model> model_;
  PlannerOptions options_;  // resolved; max_nodes is each tree's share
  std::unique_ptr<Search> search_;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_PLANNER_H_
