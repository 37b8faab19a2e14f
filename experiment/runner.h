// Copyright 2026 The pomcpe Authors.
//
// Plays whole episodes in-process: the runner simulates the true world with
// its own generator, the planner plans from its belief and is advanced with
// the action taken and the observation the world returned. Episode i of a run
// with seed S uses world seed DeriveSeed(S, 2i) and planner seed
// DeriveSeed(S, 2i + 1), so results do not depend on the number of threads
// or on the order episodes finish in.
//
// Episodes end at a terminal state, at max_steps, or when the planner cannot
// follow the world (particle depletion: Advance fails), which is counted in
// advance_failures. Models without terminal states (Tiger, .pomdp files)
// always run max_steps steps.

#ifndef POMCPE_EXPERIMENT_RUNNER_H_
#define POMCPE_EXPERIMENT_RUNNER_H_

#include <functional>
#include <ostream>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "planner/options.h"
#include "planner/planner.h"
#include "pomcpe/model.h"
#include "pomcpe/v1/summary.pb.h"
#include "view/json.h"

namespace pomcpe {

struct ExperimentConfig {
  std::string domain = "long_hallway";
  std::string params;
  std::string variant = "default";
  PlannerOptions planner;  // the seed field is ignored: seeds are per episode
  int episodes = 100;
  int max_steps = 200;
  int64_t sims_per_step = 10000;
  absl::Duration time_per_step = absl::ZeroDuration();
  uint64_t seed = 1;
  int threads = 2;
};

struct EpisodeResult {
  double discounted = 0;
  double cumulative = 0;
  int steps = 0;
  int successes = 0;
  int failures = 0;
  bool hit_step_limit = false;
  bool advance_failed = false;
  int64_t simulations = 0;
  int64_t model_steps = 0;
  double plan_seconds = 0;
};

// Called after every real step of an episode with the plan that chose the
// action, what the world did, and its observation (the index of
// step.observation, or a vector model's values).
using StepObserver = std::function<void(const PlanResult& plan, const StepResult& step,
                                        const Observation& observation)>;

// Seeds of episode i of a run with seed S.
inline uint64_t WorldSeed(uint64_t run_seed, int episode) {
  return DeriveSeed(run_seed, 2 * static_cast<uint64_t>(episode));
}
inline uint64_t PlannerSeed(uint64_t run_seed, int episode) {
  return DeriveSeed(run_seed, 2 * static_cast<uint64_t>(episode) + 1);
}

// What an episode needs of a planner, in-process or behind an RPC.
class EpisodePlanner {
 public:
  virtual ~EpisodePlanner() = default;
  virtual absl::StatusOr<PlanResult> Plan() = 0;
  // FAILED_PRECONDITION ends the episode as an advance failure (particle
  // depletion); any other error ends the whole run. `observation` is an
  // index, or the values of a model with vector observations.
  virtual absl::Status Advance(int action, const Observation& observation) = 0;
};

// Plays one episode: the world is simulated with `model` from `world_seed`,
// `planner` chooses every action.
absl::StatusOr<EpisodeResult> PlayEpisode(const Model& model, EpisodePlanner& planner,
                                          int max_steps, uint64_t world_seed,
                                          const StepObserver& observer = nullptr);

// Calls play(i) for i in [0, episodes) on `threads` threads; results by
// episode index. The first error stops the run and is returned.
absl::StatusOr<std::vector<EpisodeResult>> RunEpisodesInParallel(
    int episodes, int threads, const std::function<absl::StatusOr<EpisodeResult>(int)>& play,
    const std::function<void(int done, const EpisodeResult& last)>& progress = nullptr);

// INVALID_ARGUMENT for a non-positive episode count or step limit, or a
// budget without a positive limit.
absl::Status ValidateRun(const ExperimentConfig& config);

// One episode of `model` planned in-process with `options` (options.seed is used).
absl::StatusOr<EpisodeResult> RunEpisode(std::shared_ptr<const Model> model,
                                         const PlannerOptions& options, int64_t sims_per_step,
                                         absl::Duration time_per_step, int max_steps,
                                         uint64_t world_seed,
                                         const StepObserver& observer = nullptr);

// Called at every real step of a traced episode, after the plan and before
// Advance, with the 1-based step and the planner whose tree chose the
// action. The first error stops the inspection and is what TraceEpisode
// returns once the episode is over.
using TreeInspector = std::function<absl::Status(int step, const Model& model,
                                                 const Planner& planner)>;

// Plays episode `episode` of `config` exactly as RunExperiment would, and
// writes one line per step: the action, the root's visit share per action
// (percent) and the observation.
absl::StatusOr<EpisodeResult> TraceEpisode(const ExperimentConfig& config, int episode,
                                           std::ostream& out,
                                           const TreeInspector& inspect = nullptr);

// Sets one planner option by name from text, for flags and grid axes:
// algorithm, variant, c, e, k_threshold, entropy_discount, entropy_gate,
// entropy_decay, entropy_gamma_discount, recommendation, shaping, particles,
// search_threads, parallel_search, and the budget: sims_per_step,
// time_per_step_ms.
absl::Status SetOption(const std::string& key, const std::string& value,
                       ExperimentConfig* config);

// Runs config.episodes episodes on config.threads threads. `progress`, when
// given, is called after each episode with the number finished and that
// episode (serialised).
absl::StatusOr<pomcpe::v1::ExperimentSummary> RunExperiment(
    const ExperimentConfig& config,
    const std::function<void(int done, const EpisodeResult& last)>& progress = nullptr);

// Summary statistics of finished episodes, with the configuration echoed;
// `config.planner` must be a Planner's options() (every default resolved,
// as RunExperiment's probe does), since the summary reports them as they
// are.
pomcpe::v1::ExperimentSummary Summarize(const ExperimentConfig& config, const Model& model,
                                        const std::vector<EpisodeResult>& episodes,
                                        double wall_seconds);

// A grid "c=10,20;e=0,100" as axes of (key, values), in the order given.
absl::StatusOr<std::vector<std::pair<std::string, std::vector<std::string>>>> ParseGrid(
    const std::string& text);

// Every combination of the grid's values applied to `base`, first axis
// slowest.
absl::StatusOr<std::vector<ExperimentConfig>> ExpandGrid(const ExperimentConfig& base,
                                                         const std::string& grid);

// Human-readable table of summaries, one row each.
std::string FormatTable(const std::vector<pomcpe::v1::ExperimentSummary>& rows);


}  // namespace pomcpe

#endif  // POMCPE_EXPERIMENT_RUNNER_H_
