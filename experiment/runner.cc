// Copyright 2026 The pomcpe Authors.

#include "experiment/runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "domains/registry.h"
#include "google/protobuf/util/json_util.h"
#include "planner/planner.h"
#include "port/model_fault.h"
#include "port/mutex.h"
#include "port/provenance.h"

namespace pomcpe {
namespace {

absl::Status BadValue(const std::string& key, const std::string& value,
                      absl::string_view allowed) {
  return absl::InvalidArgumentError(
      absl::StrCat("option ", key, ": bad value '", value, "'; expected ", allowed));
}

struct MeanSe {
  double mean = 0, se = 0;
};

MeanSe Stats(const std::vector<double>& xs) {
  MeanSe out;
  if (xs.empty()) return out;
  const double n = static_cast<double>(xs.size());
  for (double x : xs) out.mean += x;
  out.mean /= n;
  if (xs.size() > 1) {
    double ss = 0;
    for (double x : xs) ss += (x - out.mean) * (x - out.mean);
    out.se = std::sqrt(ss / (n - 1) / n);
  }
  return out;
}

}  // namespace

namespace {

// The in-process planner behind the EpisodePlanner interface.
class LocalPlanner final : public EpisodePlanner {
 public:
  LocalPlanner(std::unique_ptr<Planner> planner, const Budget& budget)
      : planner_(std::move(planner)), budget_(budget) {}
  absl::StatusOr<PlanResult> Plan() override { return planner_->Plan(budget_); }
  absl::Status Advance(int action, const Observation& observation) override {
    return planner_->Advance(action, observation);
  }

 private:
  std::unique_ptr<Planner> planner_;
  Budget budget_;
};

}  // namespace

namespace {

// PlayEpisode, letting what the model throws through.
absl::StatusOr<EpisodeResult> PlayEpisodeOrThrow(const Model& model, EpisodePlanner& planner,
                                                 int max_steps, uint64_t world_seed,
                                                 const StepObserver& observer) {
  Rng world(world_seed);
  State state = model.SampleInitialState(world);
  EpisodeResult out;
  // The world's observation: its index, or the model's vector of values.
  Observation observed;
  observed.values.resize(static_cast<size_t>(model.observation_dimensions()));
  double discount = 1.0;
  for (int t = 0; t < max_steps; ++t) {
    absl::StatusOr<PlanResult> plan = planner.Plan();
    if (!plan.ok()) return plan.status();
    out.simulations += plan->simulations;
    out.model_steps += plan->model_steps;
    out.plan_seconds += absl::ToDoubleSeconds(plan->elapsed);
    const StepResult step = observed.values.empty()
                                ? model.Step(state, plan->best_action, world)
                                : model.StepObserving(state, plan->best_action, world,
                                                      observed.values.data());
    observed.index = step.observation;
    if (observer) observer(*plan, step, observed);
    out.discounted += discount * step.reward;
    out.cumulative += step.reward;
    discount *= model.discount();
    ++out.steps;
    if (step.outcome == Outcome::kSuccess) ++out.successes;
    if (step.outcome == Outcome::kFailure) ++out.failures;
    if (step.terminal) return out;
    const absl::Status advanced = planner.Advance(plan->best_action, observed);
    if (absl::IsFailedPrecondition(advanced)) {
      out.advance_failed = true;  // particle depletion: the planner lost the world
      return out;
    }
    if (!advanced.ok()) return advanced;
    state = step.next;
  }
  out.hit_step_limit = true;
  return out;
}

}  // namespace

absl::StatusOr<EpisodeResult> PlayEpisode(const Model& model, EpisodePlanner& planner,
                                          int max_steps, uint64_t world_seed,
                                          const StepObserver& observer) {
  absl::StatusOr<EpisodeResult> played;
  const absl::Status thrown = GuardModelCall("the world (the model, stepping the episode)", [&] {
    played = PlayEpisodeOrThrow(model, planner, max_steps, world_seed, observer);
  });
  if (!thrown.ok()) return thrown;
  return played;
}

absl::StatusOr<EpisodeResult> RunEpisode(std::shared_ptr<const Model> model,
                                         const PlannerOptions& options, int64_t sims_per_step,
                                         absl::Duration time_per_step, int max_steps,
                                         uint64_t world_seed, const StepObserver& observer) {
  absl::StatusOr<std::unique_ptr<Planner>> planner = Planner::Create(model, options);
  if (!planner.ok()) return planner.status();
  Budget budget;
  budget.simulations = sims_per_step;
  budget.time = time_per_step;
  LocalPlanner local(*std::move(planner), budget);
  return PlayEpisode(*model, local, max_steps, world_seed, observer);
}

absl::StatusOr<std::vector<EpisodeResult>> RunEpisodesInParallel(
    int episodes, int threads, const std::function<absl::StatusOr<EpisodeResult>(int)>& play,
    const std::function<void(int, const EpisodeResult&)>& progress) {
  std::vector<EpisodeResult> results(episodes);
  std::atomic<int> next{0};
  // What the workers share, under mu.
  struct Shared {
    Mutex mu;
    int finished ABSL_GUARDED_BY(mu) = 0;
    absl::Status error ABSL_GUARDED_BY(mu);
  } shared;
  auto worker = [&] {
    for (int i = next++; i < episodes; i = next++) {
      absl::StatusOr<EpisodeResult> r = play(i);
      MutexLock lock(&shared.mu);
      if (!r.ok()) {
        if (shared.error.ok()) shared.error = r.status();
        next = episodes;
        return;
      }
      results[i] = *r;
      ++shared.finished;
      if (progress) progress(shared.finished, results[i]);
    }
  };
  const int n = std::clamp(threads, 1, std::max(episodes, 1));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  MutexLock lock(&shared.mu);
  if (!shared.error.ok()) return shared.error;
  return results;
}

absl::Status ValidateRun(const ExperimentConfig& config) {
  if (config.episodes < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("episodes must be >= 1, got ", config.episodes));
  }
  if (config.max_steps < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_steps must be >= 1, got ", config.max_steps));
  }
  if (config.sims_per_step < 0 || config.time_per_step < absl::ZeroDuration() ||
      (config.sims_per_step == 0 && config.time_per_step == absl::ZeroDuration())) {
    return absl::InvalidArgumentError(
        "need sims_per_step > 0 and/or time_per_step > 0 (neither negative)");
  }
  return absl::OkStatus();
}

absl::Status SetOption(const std::string& key, const std::string& value,
                       ExperimentConfig* config) {
  PlannerOptions& o = config->planner;
  double number = 0;
  const bool numeric = absl::SimpleAtod(value, &number);
  if (key == "algorithm") {
    if (value == "pomcp") {
      // Plain POMCP: no entropy term, and the thesis's argmax-Q
      // recommendation whatever variant was set before.
      o.algorithm = Algorithm::kPomcp;
      o.recommendation = Recommendation::kAuto;
      config->variant.clear();
    } else if (value == "pomcpe") {
      o.algorithm = Algorithm::kPomcpe;
    } else {
      return BadValue(key, value, "pomcp or pomcpe");
    }
  } else if (key == "variant") {
    // A variant is a set of POMCPe parameters; POMCP has none.
    PlannerOptions preset = o;
    if (absl::Status s = ApplyVariant(value, &preset); !s.ok()) return s;
    if (o.algorithm == Algorithm::kPomcpe) {
      o = preset;
      config->variant = value;
    }
  } else if (key == "entropy_decay") {
    absl::StatusOr<EntropyDecay> decay = ParseEntropyDecay(value);
    if (!decay.ok()) return decay.status();
    o.entropy_decay = *decay;
  } else if (key == "recommendation") {
    absl::StatusOr<Recommendation> r = ParseRecommendation(value);
    if (!r.ok()) return r.status();
    o.recommendation = *r;
  } else if (bool* flag = key == "entropy_gamma_discount" ? &o.entropy_gamma_discount
                          : key == "entropy_gate_hard"    ? &o.entropy_gate_hard
                          : key == "entropy_cap"          ? &o.entropy_cap
                                                          : nullptr) {
    if (value == "true" || value == "1") {
      *flag = true;
    } else if (value == "false" || value == "0") {
      *flag = false;
    } else {
      return BadValue(key, value, "true or false");
    }
  } else if (key == "c" || key == "e" || key == "entropy_discount" ||
             key == "entropy_gate" || key == "shaping" || key == "k_observation" ||
             key == "alpha_observation") {
    if (!numeric || std::isnan(number)) return BadValue(key, value, "a number");
    if (key == "c") o.c = number;
    if (key == "e") o.e = number;
    if (key == "entropy_discount") o.entropy_discount = number;
    if (key == "entropy_gate") o.entropy_gate = number;
    if (key == "shaping") o.shaping = number;
    if (key == "k_observation") o.k_observation = number;
    if (key == "alpha_observation") o.alpha_observation = number;
  } else if (key == "k_threshold" || key == "particles" || key == "search_threads") {
    int integer = 0;
    if (!absl::SimpleAtoi(value, &integer)) return BadValue(key, value, "an integer");
    if (key == "k_threshold") o.k_threshold = integer;
    if (key == "particles") o.particles = integer;
    if (key == "search_threads") o.search_threads = integer;
  } else if (key == "value_scale") {
    absl::StatusOr<ValueScale> scale = ParseValueScale(value);
    if (!scale.ok()) return scale.status();
    o.value_scale = *scale;
  } else if (key == "leaf_value") {
    absl::StatusOr<LeafValue> leaf = ParseLeafValue(value);
    if (!leaf.ok()) return leaf.status();
    o.leaf_value = *leaf;
  } else if (key == "parallel_search") {
    absl::StatusOr<ParallelSearch> parallel = ParseParallelSearch(value);
    if (!parallel.ok()) return parallel.status();
    o.parallel_search = *parallel;
  } else if (key == "sims_per_step") {
    int64_t sims = 0;
    if (!absl::SimpleAtoi(value, &sims) || sims < 0) {
      return BadValue(key, value, "an integer >= 0");
    }
    config->sims_per_step = sims;
  } else if (key == "time_per_step_ms") {
    if (!numeric || !(number >= 0) || number > 1e9) {
      return BadValue(key, value, "milliseconds in [0, 1e9]");
    }
    config->time_per_step = absl::Milliseconds(number);
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "unknown option '", key,
        "'; allowed: algorithm, variant, c, e, k_threshold, entropy_discount, "
        "entropy_gate, entropy_gate_hard, entropy_cap, entropy_decay, entropy_gamma_discount, "
        "recommendation, shaping, value_scale, leaf_value, k_observation, alpha_observation, "
        "particles, search_threads, parallel_search, sims_per_step, time_per_step_ms"));
  }
  return absl::OkStatus();
}

pomcpe::v1::ExperimentSummary Summarize(const ExperimentConfig& config, const Model& model,
                                        const std::vector<EpisodeResult>& episodes,
                                        double wall_seconds) {
  pomcpe::v1::ExperimentSummary s;
  const PlannerOptions& o = config.planner;
  s.set_domain(config.domain);
  s.set_params(config.params);
  const bool entropy = o.algorithm == Algorithm::kPomcpe;
  s.set_algorithm(entropy ? "pomcpe" : "pomcp");
  s.set_variant(entropy ? config.variant : "");
  s.set_c(o.c);
  s.set_e(entropy ? o.e : 0);
  s.set_value_scale(ValueScaleName(o.value_scale));
  s.set_leaf_value(LeafValueName(o.leaf_value));
  if (!std::isnan(o.k_observation)) s.set_k_observation(o.k_observation);
  if (!std::isnan(o.alpha_observation)) s.set_alpha_observation(o.alpha_observation);
  s.set_k_threshold(o.k_threshold);
  s.set_entropy_discount(o.entropy_discount);
  s.set_entropy_gate(o.entropy_gate);
  s.set_entropy_decay(EntropyDecayName(o.entropy_decay));
  s.set_entropy_gamma_discount(o.entropy_gamma_discount);
  s.set_entropy_gate_hard(o.entropy_gate_hard);
  s.set_entropy_cap(entropy && o.entropy_cap);
  s.set_recommendation(RecommendationName(o.recommendation));
  s.set_particles(o.particles);
  s.set_shaping(entropy ? o.shaping : 0);
  s.set_sims_per_step(static_cast<int32_t>(config.sims_per_step));
  s.set_time_per_step_ms(absl::ToDoubleMilliseconds(config.time_per_step));
  s.set_max_steps(config.max_steps);
  s.set_seed(config.seed);
  s.set_search_threads(o.search_threads);
  s.set_parallel_search(ParallelSearchName(o.parallel_search));
  const Provenance here = CurrentProvenance();
  s.set_commit(here.commit);
  s.set_host(here.host);
  s.set_date(here.date);
  s.set_cpus(here.cpus);
  s.set_episodes(static_cast<int32_t>(episodes.size()));

  std::vector<double> discounted, cumulative;
  double steps = 0, sims = 0, model_steps = 0, plan_seconds = 0;
  int64_t successes = 0, failures = 0, limits = 0, advance_failures = 0;
  for (const EpisodeResult& e : episodes) {
    discounted.push_back(e.discounted);
    cumulative.push_back(e.cumulative);
    steps += e.steps;
    sims += static_cast<double>(e.simulations);
    model_steps += static_cast<double>(e.model_steps);
    plan_seconds += e.plan_seconds;
    successes += e.successes;
    failures += e.failures;
    if (model.episodic() && (e.hit_step_limit || e.advance_failed)) ++limits;
    advance_failures += e.advance_failed;
  }
  const MeanSe d = Stats(discounted), c = Stats(cumulative);
  s.set_mean_discounted(d.mean);
  s.set_se_discounted(d.se);
  s.set_mean_cumulative(c.mean);
  s.set_se_cumulative(c.se);
  const int64_t events = successes + failures + limits;
  s.set_success_rate(events > 0 ? static_cast<double>(successes) / events : 0.0);
  const double n = std::max<double>(1.0, static_cast<double>(episodes.size()));
  s.set_mean_steps(steps / n);
  s.set_sims_per_sec(plan_seconds > 0 ? sims / plan_seconds : 0);
  s.set_mean_sims_per_step(steps > 0 ? sims / steps : 0);
  s.set_model_steps_per_sim(sims > 0 ? model_steps / sims : 0);
  s.set_advance_failures(static_cast<int32_t>(advance_failures));
  s.set_wall_seconds(wall_seconds);
  return s;
}

// RunExperiment and TraceEpisode, letting what the model throws through.
absl::StatusOr<pomcpe::v1::ExperimentSummary> RunExperimentOrThrow(
    const ExperimentConfig& config, const std::function<void(int, const EpisodeResult&)>& progress);
absl::StatusOr<EpisodeResult> TraceEpisodeOrThrow(const ExperimentConfig& config, int episode,
                                                  std::ostream& out, const TreeInspector& inspect);

absl::StatusOr<pomcpe::v1::ExperimentSummary> RunExperiment(
    const ExperimentConfig& config,
    const std::function<void(int, const EpisodeResult&)>& progress) {
  absl::StatusOr<pomcpe::v1::ExperimentSummary> summary;
  const absl::Status thrown = GuardModelCall("the model, asked for the summary's names,", [&] {
    summary = RunExperimentOrThrow(config, progress);
  });
  const absl::Status status = thrown.ok() ? summary.status() : thrown;
  if (!status.ok()) return NameDomain(status, config.domain);
  return summary;
}

absl::StatusOr<pomcpe::v1::ExperimentSummary> RunExperimentOrThrow(
    const ExperimentConfig& config,
    const std::function<void(int, const EpisodeResult&)>& progress) {
  if (absl::Status s = ValidateRun(config); !s.ok()) return s;
  absl::StatusOr<std::unique_ptr<Model>> made = MakeModel(config.domain, config.params);
  if (!made.ok()) return made.status();
  std::shared_ptr<const Model> model = *std::move(made);
  // Fail early on bad options rather than in every worker. The episodes
  // and the summary take the probe's options, with every default resolved
  // (c, e, the leaf value, the recommendation), so the summary reports the
  // rule Planner::Create applied rather than a copy of it.
  ExperimentConfig resolved = config;
  {
    absl::StatusOr<std::unique_ptr<Planner>> probe = Planner::Create(model, config.planner);
    if (!probe.ok()) return probe.status();
    resolved.planner = (*probe)->options();
  }
  const auto start = std::chrono::steady_clock::now();
  auto results = RunEpisodesInParallel(
      config.episodes, config.threads,
      [&](int i) {
        PlannerOptions options = resolved.planner;
        options.seed = PlannerSeed(config.seed, i);
        return RunEpisode(model, options, config.sims_per_step, config.time_per_step,
                          config.max_steps, WorldSeed(config.seed, i));
      },
      progress);
  if (!results.ok()) return results.status();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Summarize(resolved, *model, *results, wall);
}

absl::StatusOr<EpisodeResult> TraceEpisode(const ExperimentConfig& config, int episode,
                                           std::ostream& out, const TreeInspector& inspect) {
  absl::StatusOr<EpisodeResult> traced;
  const absl::Status thrown = GuardModelCall("the model, asked for the trace's names,", [&] {
    traced = TraceEpisodeOrThrow(config, episode, out, inspect);
  });
  const absl::Status status = thrown.ok() ? traced.status() : thrown;
  if (!status.ok()) return NameDomain(status, config.domain);
  return traced;
}

absl::StatusOr<EpisodeResult> TraceEpisodeOrThrow(const ExperimentConfig& config, int episode,
                                                  std::ostream& out,
                                                  const TreeInspector& inspect) {
  absl::StatusOr<std::unique_ptr<Model>> made = MakeModel(config.domain, config.params);
  if (!made.ok()) return made.status();
  std::shared_ptr<const Model> model = *std::move(made);
  PlannerOptions options = config.planner;
  options.seed = PlannerSeed(config.seed, episode);
  absl::StatusOr<std::unique_ptr<Planner>> created = Planner::Create(model, options);
  if (!created.ok()) return created.status();
  const Planner& planner = **created;
  Budget budget;
  budget.simulations = config.sims_per_step;
  budget.time = config.time_per_step;
  LocalPlanner local(*std::move(created), budget);
  int t = 0;
  absl::Status inspected;
  auto print = [&](const PlanResult& plan, const StepResult& step, const Observation& seen) {
    int64_t total = 0;
    for (const ActionStats& a : plan.actions) total += a.visits;
    std::string visits;
    for (const ActionStats& a : plan.actions) {
      absl::StrAppendFormat(&visits, " %s=%.0f%%", model->ActionName(a.action),
                            100.0 * a.visits / std::max<int64_t>(total, 1));
    }
    out << absl::StrFormat("step %3d  %-12s visits:%s  -> %s  r=%g%s\n", ++t,
                           model->ActionName(plan.best_action), visits,
                           ObservationText(*model, seen), step.reward,
                           step.terminal ? " (terminal)" : "");
    if (inspect && inspected.ok()) inspected = inspect(t, *model, planner);
  };
  absl::StatusOr<EpisodeResult> result = PlayEpisode(
      *model, local, config.max_steps, WorldSeed(config.seed, episode), print);
  if (!inspected.ok()) return inspected;
  return result;
}

absl::StatusOr<std::vector<std::pair<std::string, std::vector<std::string>>>> ParseGrid(
    const std::string& text) {
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (absl::string_view axis : absl::StrSplit(text, ';', absl::SkipWhitespace())) {
    const size_t eq = axis.find('=');
    if (eq == absl::string_view::npos || eq == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("grid axis '", axis, "' must look like key=v1,v2,..."));
    }
    std::vector<std::string> values =
        absl::StrSplit(axis.substr(eq + 1), ',', absl::SkipWhitespace());
    if (values.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("grid axis '", axis, "' has no values"));
    }
    axes.emplace_back(std::string(axis.substr(0, eq)), std::move(values));
  }
  if (axes.empty()) return absl::InvalidArgumentError("empty grid");
  return axes;
}

absl::StatusOr<std::vector<ExperimentConfig>> ExpandGrid(const ExperimentConfig& base,
                                                         const std::string& grid) {
  auto axes = ParseGrid(grid);
  if (!axes.ok()) return axes.status();
  std::vector<ExperimentConfig> configs = {base};
  for (const auto& [key, values] : *axes) {
    std::vector<ExperimentConfig> expanded;
    for (const ExperimentConfig& c : configs) {
      for (const std::string& v : values) {
        ExperimentConfig next = c;
        if (absl::Status s = SetOption(key, v, &next); !s.ok()) return s;
        expanded.push_back(std::move(next));
      }
    }
    configs = std::move(expanded);
  }
  return configs;
}

std::string FormatTable(const std::vector<pomcpe::v1::ExperimentSummary>& rows) {
  std::string out = absl::StrFormat(
      "%-12s %-16s %-7s %-8s %6s %6s %5s %5s %4s %-6s %-6s | %18s %18s %7s %6s %9s %9s\n",
      "domain", "params", "algo", "variant", "c", "e", "lam", "gate", "K", "decay", "rec",
      "discounted", "cumulative", "success", "steps", "sims/s", "sims/step");
  for (const auto& r : rows) {
    // The entropy columns mean nothing for POMCP.
    const bool e = r.algorithm() == "pomcpe";
    // A number with `digits` decimals.
    auto num = [e](int digits, double v) {
      return e ? absl::StrFormat("%.*f", digits, v) : std::string("-");
    };
    absl::StrAppendFormat(
        &out,
        "%-12s %-16s %-7s %-8s %6.1f %6s %5s %5s %4s %-6s %-6s | %9.3f +- %6.3f %9.3f +- "
        "%6.3f %6.1f%% %6.1f %9.0f %9.0f\n",
        r.domain(), r.params().empty() ? "-" : r.params(), r.algorithm(),
        r.variant().empty() ? "-" : r.variant(), r.c(), num(1, r.e()),
        num(2, r.entropy_discount()), num(1, r.entropy_gate()),
        num(0, r.k_threshold()), e ? r.entropy_decay() : "-", r.recommendation(),
        r.mean_discounted(), r.se_discounted(), r.mean_cumulative(), r.se_cumulative(),
        100 * r.success_rate(), r.mean_steps(), r.sims_per_sec(), r.mean_sims_per_step());
  }
  return out;
}


}  // namespace pomcpe
