// Copyright 2026 The pomcpe Authors.
//
// Configuration, budgets and results of a Planner (planner/planner.h).

#ifndef POMCPE_PLANNER_OPTIONS_H_
#define POMCPE_PLANNER_OPTIONS_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "pomcpe/model.h"

namespace pomcpe {

enum class Algorithm { kPomcp, kPomcpe };

// How the entropy term of POMCPe's selection score shrinks with N(b, a).
enum class EntropyDecay {
  // e * (DH + maxDH) / sqrt(log(N(b,a) + 1)): the thesis's form. It decays so
  // slowly that one action takes almost every visit.
  kLog,
  // e * (DH + maxDH) * sqrt(log N(b) / N(b,a)): shrinks like the UCB1 term, so
  // the bonus steers exploration without swamping Q.
  kUcb,
  // e * (DH + maxDH) / N(b,a).
  kLinear,
};

// How the action to execute is chosen after the search.
enum class Recommendation {
  // kVisits for POMCPe with rollouts, kQ otherwise (DefaultRecommendation,
  // planner/planner.h); resolved by Planner::Create.
  kAuto,
  kQ,       // argmax Q (ties: more visits): the thesis's rule.
  kVisits,  // argmax N(b,a) (ties: higher Q).
  // argmax Q among the actions with at least half the visits of the most
  // visited one: Q decides, but only between well-estimated actions.
  kQVisited,
  // kVisits while the root belief is uncertain (H > 0), kQ once it is
  // certain: with nothing left to learn the entropy term is silent and the
  // search is plain POMCP, whose recommendation is argmax Q.
  kVisitsThenQ,
  // argmax Q + e (DH + maxDH): the value with the information bonus
  // undecayed and no exploration term.
  kValuePlusInformation,
};

// The unit that c and e are measured in.
enum class ValueScale {
  // Units of return, as Q itself: by default c is the model's one-step
  // reward range (Silver & Veness) and e a quarter of it.
  kAbsolute,
  // Multiples of the spread of Q in the tree: max Q - min Q over every
  // action node backed up since the tree began (restored, or advanced to a
  // history it had not reached), as MuZero's search normalises Q to [0, 1],
  // and the reward range until two values differ. One unitless c then serves models whose returns differ in
  // scale and in horizon; by default c = 1 and e = 0.25.
  kTreeRange,
};

// How the search values a belief node it has just added to the tree.
enum class LeafValue {
  // kBeliefBound where planner/belief_bound_cache.h's AutomaticBeliefBound
  // finds the bound worth it (it can be built, the model is small enough
  // for the exact filter, and the bound says more at the start than a blind
  // policy), else kRollout. Planner::Create resolves it: a planner's
  // options() hold the choice made.
  kAuto,
  // A rollout from the simulated state to the horizon: random actions, or
  // the model's rollout policy.
  kRollout,
  // The lower bound of planner/belief_bound.h at the exact belief there,
  // which each simulation filters along its path from the root's
  // particles. For enumerable models with a discount below 1; where
  // information is far from its use, it is what points the search at it.
  kBeliefBound,
};

// How search_threads > 1 share the work of one Plan.
enum class ParallelSearch {
  // Root parallelisation: independent trees, root statistics merged.
  // Reproducible with a simulation budget.
  kRootTrees,
  // Tree parallelisation: the threads grow one tree under one lock, with
  // virtual loss. Deeper than several small trees, but not reproducible.
  kSharedTree,
};

// Field defaults are the "default" variant: the POMCPe form chosen from the
// measurements in docs/pomcpe.md. ApplyVariant("thesis") gives the thesis's
// form exactly (planner/planner.h) (lambda = 1, no gate, log decay, argmax Q).
struct PlannerOptions {
  Algorithm algorithm = Algorithm::kPomcpe;

  // UCB1 exploration constant, in units of value_scale. NaN: the model's
  // reward range (max_reward - min_reward), as Silver & Veness do, or 1 on
  // the tree's range.
  double c = std::numeric_limits<double>::quiet_NaN();
  // Weight of the entropy term, in units of value_scale per nat. NaN:
  // DefaultEntropyWeight() (planner.h): 0 under the belief bound, else R / 4
  // (0.25 on the tree's range). e = 0 makes POMCPe select exactly as POMCP.
  double e = std::numeric_limits<double>::quiet_NaN();
  ValueScale value_scale = ValueScale::kAbsolute;
  LeafValue leaf_value = LeafValue::kAuto;
  // A one-step reduction is offered upward (to maxDH) only once its action
  // node's children hold at least this many particles. The thesis uses 10.
  int k_threshold = 20;
  // lambda in (0, 1]: a reduction found d action levels below is multiplied
  // by lambda^d before it competes for maxDH. 1 = the thesis.
  double entropy_discount = 0.7;
  // Also multiply that reduction by gamma^d (the planning discount), so a
  // reduction far away is worth less, as a reward would be.
  bool entropy_gamma_discount = false;
  EntropyDecay entropy_decay = EntropyDecay::kLog;
  // Noise gate z: the plug-in entropy of a small particle set is biased low
  // by about (m - 1) / (2 n) (Miller-Madow), so a one-step reduction counts
  // only beyond z (m_b - 1) / (2 n_a), m_b the distinct states of the parent
  // belief, n_a the particles in the action's children. 0 = no gate.
  double entropy_gate = 30.0;
  // How the gate applies. false: DH - margin (soft threshold: the counted
  // reduction grows with the particle count). true: DH if it exceeds the
  // margin, else 0 (hard threshold: a reduction found once is worth the same
  // however many particles confirm it, so only distance tells paths apart).
  bool entropy_gate_hard = false;
  // Cap the entropy term's information DH + maxDH at a node b at H(b): a
  // belief cannot learn more about the state than it is uncertain of. The
  // reductions found below b also count entropy that the path's own noisy
  // transitions created (a robot that moves blindly and then relocalises),
  // which without the cap earns a bonus even where b is certain.
  bool entropy_cap = true;
  Recommendation recommendation = Recommendation::kAuto;
  // Weight w of potential-based entropy shaping (Ng, Harada & Russell 1999,
  // potential -w H(b)): each tree step's return gains w (H(b) - gamma H(b')),
  // H taken from a node once it holds k_threshold particles. Information
  // then enters Q itself, discounted by distance, and stops paying once the
  // belief is certain. 0 = off (the thesis has no shaping).
  double shaping = 0.0;

  // Observation progressive widening (Couetoux et al. 2011; POMCPOW,
  // Sunberg & Kochenderfer 2018): an action node (b, a) visited N times
  // gets a new observation child only while it has at most k_observation *
  // N^alpha_observation of them; otherwise a simulation goes on into one of
  // them, chosen in proportion to the particles it holds, and the particle
  // it adds there is weighted by the likelihood of that child's
  // observation (planner/weighted_belief.h). For models with vector
  // observations, or too many to meet one twice. NaN: on, with
  // kDefaultObservationWidening, for a model with vector observations; off
  // (each observation its own child, as POMCP) for one with indexed ones.
  // 0: off, which a model with vector observations cannot be planned with.
  double k_observation = std::numeric_limits<double>::quiet_NaN();
  double alpha_observation = std::numeric_limits<double>::quiet_NaN();

  // Particles at the root: sampled from the model's initial distribution at
  // creation, and the target of the rejection top-up after Advance.
  int particles = 1000;
  // Top up the new root after Advance when it holds fewer than this many
  // particles. -1: `particles`.
  int min_particles = -1;
  // Top-up steps per missing particle (rejection tries, or importance
  // samples for a model with an observation likelihood).
  int topup_tries_per_particle = 20;

  // Planning discount. NaN: the model's discount.
  double gamma = std::numeric_limits<double>::quiet_NaN();
  // A simulation stops when gamma^depth < epsilon, or at max_depth.
  double epsilon = 0.01;
  int max_depth = 100;
  // Tree size limit in belief nodes; the tree stops growing there and the
  // search goes on with rollouts below it. 0 = unlimited.
  int64_t max_nodes = 0;

  uint64_t seed = 1;

  // Threads one Plan searches with; 1 is the single-tree search. Above 1,
  // parallel_search says how. kRootTrees: as many independent trees (own
  // root particles, own generator seeded from `seed`, max_nodes shared out)
  // searched at once and their root statistics merged; with a simulation
  // budget (split evenly over the trees) every setting gives the same
  // results on every run. kSharedTree: one tree, the whole max_nodes, not
  // reproducible. docs/performance.md measures both against one thread.
  int search_threads = 1;
  ParallelSearch parallel_search = ParallelSearch::kRootTrees;
  // Shared tree only: a simulation in flight counts at once as a visit of
  // each action node on its path that returned Q - virtual_loss * c, so that
  // the other threads' UCB1 turns elsewhere until its result replaces it.
  // >= 0; 0 counts the visit without the loss.
  double virtual_loss = 1.0;
};

inline constexpr int kMaxSearchThreads = 64;
// k_observation and alpha_observation when widening is on by default: the
// values Sunberg & Kochenderfer's Light Dark runs used (k = 5, alpha =
// 1/15; docs/decisions/0022).
inline constexpr double kDefaultObservationWidening = 5.0;
inline constexpr double kDefaultObservationWideningExponent = 1.0 / 15.0;
// The most particles a root may hold: PlannerOptions::particles and
// min_particles, and the sum of a checkpoint's counts (Planner::Restore).
inline constexpr int64_t kMaxParticles = 10'000'000;

// OK, or INVALID_ARGUMENT naming the first field of `options` outside its
// range (or a model whose reward range, which c's and e's defaults are made
// from, is unordered or past +-1e100), or a combination the search cannot
// run (observation widening without the model's observation likelihood,
// with a shared tree, with the belief bound, or with POMCPe's entropy term,
// which is not yet defined on a weighted belief). `options` has c, gamma,
// min_particles and the widening resolved; e may still be NaN (its default
// waits for the leaf value). Planner::Create calls it; nothing else need.
absl::Status ValidatePlannerOptions(const Model& model, const PlannerOptions& options);

// Whether `options` (with the widening resolved) widen observations.
inline bool WidensObservations(const PlannerOptions& options) {
  return options.k_observation > 0;
}
// Whether a search with `options` keeps POMCPe's entropy statistics: POMCPe
// on a tree whose beliefs are particle multisets (not widened).
inline bool TracksEntropy(const PlannerOptions& options) {
  return options.algorithm == Algorithm::kPomcpe && !WidensObservations(options);
}

// The named parameter sets (ExperimentConfig::variant, PlannerConfig.variant).
//   "thesis": the thesis's form exactly (K_threshold 10, log decay, no gate,
//             lambda = 1, argmax Q, no shaping).
//   "default": the form chosen from this project's measurements (docs/pomcpe.md).
//   "custom": nothing preset; every field as given.
absl::Status ApplyVariant(absl::string_view variant, PlannerOptions* options);

// Names of the enums as flags and the API spell them ("log", "ucb",
// "linear"; "auto", "q", "visits", "q_visited", "visits_then_q",
// "value_plus_information"), and their parsers (INVALID_ARGUMENT listing
// the allowed names).
const char* EntropyDecayName(EntropyDecay decay);
absl::StatusOr<EntropyDecay> ParseEntropyDecay(absl::string_view name);
const char* RecommendationName(Recommendation recommendation);
absl::StatusOr<Recommendation> ParseRecommendation(absl::string_view name);
// "absolute", "tree_range".
const char* ValueScaleName(ValueScale scale);
absl::StatusOr<ValueScale> ParseValueScale(absl::string_view name);
// "rollout", "belief_bound".
const char* LeafValueName(LeafValue leaf);
absl::StatusOr<LeafValue> ParseLeafValue(absl::string_view name);
// "root_trees", "shared_tree".
const char* ParallelSearchName(ParallelSearch parallel);
absl::StatusOr<ParallelSearch> ParseParallelSearch(absl::string_view name);


// When to stop a Plan call; whichever limit is reached first ends it. At
// least one of `simulations` and `time` must be positive.
struct Budget {
  int64_t simulations = 0;               // 0 = no simulation limit
  absl::Duration time = absl::ZeroDuration();  // zero = no time limit
  // Absolute deadline (for example a caller's RPC deadline).
  absl::Time deadline = absl::InfiniteFuture();
  // When `time` started counting, e.g. when a request arrived, so that time
  // spent waiting for a core counts against it. InfinitePast: when Plan is
  // called.
  absl::Time started = absl::InfinitePast();
  // Set from another thread to stop the search early.
  const std::atomic<bool>* cancel = nullptr;
  // Polled about once a millisecond; returning true stops the search early.
  // For callers whose cancellation is a query, e.g. an RPC's IsCancelled().
  // It may block (the server hands its core to another search there); the
  // clock is read again after it returns.
  std::function<bool()> should_stop;
};

}  // namespace pomcpe

#endif  // POMCPE_PLANNER_OPTIONS_H_
