// Copyright 2026 The pomcpe Authors.

#include "server/convert.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "domains/registry.h"
#include "google/protobuf/util/time_util.h"
#include "port/quote.h"
#include "port/status_reason.h"

namespace pomcpe {
namespace {

using google::protobuf::util::TimeUtil;

constexpr int kMaxListedObservations = 10000;
constexpr int64_t kMaxStateNames = 10000;
// Names a refusal lists of the ones a model has.
constexpr int kListedNames = 24;

absl::Duration DurationOf(const google::protobuf::Duration& d) {
  return absl::Seconds(d.seconds()) + absl::Nanoseconds(d.nanos());
}

std::string NameList(const Model& model, bool actions) {
  const int n = actions ? model.num_actions() : model.num_observations();
  std::vector<std::string> names;
  for (int i = 0; i < n && i < kListedNames; ++i) {
    names.push_back(actions ? model.ActionName(i) : model.ObservationName(i));
  }
  std::string list = absl::StrJoin(names, ", ");
  if (n > kListedNames) absl::StrAppend(&list, ", ... (", n, " in all)");
  return list;
}

absl::StatusOr<int> Resolve(const Model& model, bool action, bool by_name,
                            const std::string& name, int index) {
  const int n = action ? model.num_actions() : model.num_observations();
  const char* what = action ? "action" : "observation";
  if (by_name) {
    if (action) {
      for (int i = 0; i < n; ++i) {
        if (model.ActionName(i) == name) return i;
      }
    } else if (const int o = model.ObservationIndex(name); o >= 0 && o < n) {
      return o;
    }
    return absl::InvalidArgumentError(absl::StrCat("unknown ", what, " ", Quote(name),
                                                   "; allowed: ", NameList(model, action)));
  }
  if (index < 0 || index >= n) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, "_index ", index, " out of range [0, ", n, ")"));
  }
  return index;
}

}  // namespace

absl::StatusOr<Budget> BudgetOf(const v1::PlanRequest& request, const BudgetLimits& limits) {
  Budget budget;
  const google::protobuf::Duration& d = request.time_budget();
  if (d.seconds() < 0 || d.nanos() < 0) {
    return absl::InvalidArgumentError("time_budget must not be negative");
  }
  budget.time = DurationOf(d);
  if (budget.time > limits.max_time) {
    return AtServerLimit(absl::InvalidArgumentError(absl::StrCat(
        "time_budget ", absl::FormatDuration(budget.time), " exceeds the server's --max_budget of ",
        absl::FormatDuration(limits.max_time))));
  }
  if (request.max_simulations() < 0 || request.max_simulations() > limits.max_simulations) {
    return AtServerLimit(absl::InvalidArgumentError(
        absl::StrCat("max_simulations must be in [0, ", limits.max_simulations, "], got ",
                     request.max_simulations())));
  }
  budget.simulations = request.max_simulations();
  if (budget.simulations == 0 && budget.time == absl::ZeroDuration()) {
    return absl::InvalidArgumentError(
        "the budget needs a positive time_budget and/or max_simulations");
  }
  return budget;
}

absl::StatusOr<absl::Duration> ReportIntervalOf(const v1::PlanStreamRequest& request) {
  if (!request.has_report_interval()) return absl::Milliseconds(100);
  const absl::Duration interval = DurationOf(request.report_interval());
  if (interval < absl::Milliseconds(1)) {
    return absl::InvalidArgumentError("report_interval must be at least 1ms");
  }
  return interval;
}

absl::StatusOr<int> ActionOf(const Model& model, const v1::AdvanceRequest& request) {
  if (request.action_case() == v1::AdvanceRequest::ACTION_NOT_SET) {
    return absl::InvalidArgumentError("give the action as action_index or action_name");
  }
  return Resolve(model, /*action=*/true, request.action_case() == v1::AdvanceRequest::kActionName,
                 request.action_name(), request.action_index());
}

absl::StatusOr<Observation> ObservationOf(const Model& model, const v1::AdvanceRequest& request) {
  const int dimensions = model.observation_dimensions();
  if (dimensions > 0) {
    if (request.observation_case() != v1::AdvanceRequest::kObservationValues) {
      return absl::InvalidArgumentError(absl::StrCat(
          "this domain's observations are vectors of ", dimensions,
          " values: give them as observation_values"));
    }
    // Their count and finiteness are the planner's to check (Advance).
    const auto& values = request.observation_values().values();
    return Observation::Values({values.begin(), values.end()});
  }
  if (request.observation_case() == v1::AdvanceRequest::OBSERVATION_NOT_SET) {
    return absl::InvalidArgumentError("give the observation as observation_index or observation_name");
  }
  if (request.observation_case() == v1::AdvanceRequest::kObservationValues) {
    return absl::InvalidArgumentError(
        "this domain's observations are indices: give observation_index or observation_name, "
        "not observation_values");
  }
  absl::StatusOr<int> index = Resolve(
      model, /*action=*/false, request.observation_case() == v1::AdvanceRequest::kObservationName,
      request.observation_name(), request.observation_index());
  if (!index.ok()) return index.status();
  return Observation::Index(*index);
}

absl::StatusOr<TreeQuery> TreeQueryOf(const v1::GetTreeRequest& request) {
  TreeQuery query;
  if (request.has_max_depth()) query.max_depth = request.max_depth();
  if (request.has_max_nodes()) query.max_nodes = request.max_nodes();
  query.min_visits = request.min_visits();
  if (query.max_depth < 1 || query.max_depth > 100) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_depth must be in [1, 100], got ", query.max_depth));
  }
  if (query.max_nodes < 1 || query.max_nodes > 10000) {
    return AtServerLimit(absl::InvalidArgumentError(
        absl::StrCat("max_nodes must be in [1, 10000] (the limit), got ", query.max_nodes)));
  }
  if (query.min_visits < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("min_visits must be >= 0, got ", query.min_visits));
  }
  return query;
}

void Describe(const Model& model, const std::string& domain, const std::string& params,
              v1::DomainDescription* out) {
  out->set_domain(domain);
  out->set_params(params);
  out->set_num_states(model.num_states());
  for (int a = 0; a < model.num_actions(); ++a) out->add_action_names(model.ActionName(a));
  out->set_num_observations(model.num_observations());
  out->set_observation_dimensions(model.observation_dimensions());
  if (model.num_observations() <= kMaxListedObservations) {
    for (int o = 0; o < model.num_observations(); ++o) {
      out->add_observation_names(model.ObservationName(o));
    }
  }
  out->set_discount(model.discount());
  out->set_min_reward(model.min_reward());
  out->set_max_reward(model.max_reward());
  out->set_episodic(model.episodic());
  if (model.enumerable() && model.num_states() <= kMaxStateNames) {
    for (State s : model.States()) out->add_state_names(model.StateToString(s));
  }
}

void ListDomains(v1::ListDomainsResponse* out) {
  for (const DomainInfo& info : AllDomains()) {
    v1::DomainInfo* d = out->add_domains();
    d->set_name(info.name);
    d->set_description(info.description);
    for (const DomainParameter& p : info.parameters) {
      v1::DomainParameter* q = d->add_parameters();
      q->set_name(p.name);
      q->set_default_value(p.default_value);
      q->set_description(p.description);
    }
  }
}

void FillBelief(const Planner& planner, int top_k, v1::Belief* out) {
  FillBelief(planner.Belief(top_k), out);
}

void FillBelief(const BeliefSummary& b, v1::Belief* out) {
  out->set_entropy(b.entropy);
  out->set_particles(b.particles);
  out->set_distinct_states(b.distinct_states);
  for (const BeliefSummary::Entry& e : b.top) {
    v1::BeliefState* s = out->add_top();
    s->set_state(e.state);
    s->set_name(e.name);
    s->set_probability(e.probability);
  }
}

google::protobuf::Duration ProtoDuration(absl::Duration d) {
  return TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(d));
}

void FillPlan(const Model& model, const PlanResult& r, v1::PlanResponse* out) {
  out->set_best_action(r.best_action);
  out->set_best_action_name(r.best_action >= 0 ? model.ActionName(r.best_action) : "");
  out->clear_actions();
  for (const ActionStats& a : r.actions) {
    v1::ActionStatistics* s = out->add_actions();
    s->set_action(a.action);
    s->set_name(model.ActionName(a.action));
    s->set_visits(a.visits);
    s->set_q(a.q);
    s->set_dh(a.dh);
    s->set_max_dh(a.max_dh);
  }
  out->set_simulations(r.simulations);
  *out->mutable_elapsed() = ProtoDuration(r.elapsed);
  out->set_nodes(r.nodes);
  out->set_max_depth(r.max_depth);
  out->set_stopped_early(r.stopped_early);
  out->set_tree_full(r.tree_full);
}

}  // namespace pomcpe
