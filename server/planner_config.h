// Copyright 2026 The pomcpe Authors.
//
// pomcpe.v1.PlannerConfig <-> PlannerOptions. The server reads a client's
// config with it; clients (the CLI's `run`) write theirs with it, so the two
// sides agree on every default.

#ifndef POMCPE_SERVER_PLANNER_CONFIG_H_
#define POMCPE_SERVER_PLANNER_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"
#include "planner/options.h"
#include "pomcpe/v1/planner_service.pb.h"

namespace pomcpe {

// Unset fields keep PlannerOptions' defaults (after the variant). Validates
// only what the planner cannot (names, particles in [1, max_particles]);
// Planner::Create checks the rest. INVALID_ARGUMENT names the field.
absl::StatusOr<PlannerOptions> OptionsFromConfig(const pomcpe::v1::PlannerConfig& config,
                                                 int max_particles);

// Every field set, so that OptionsFromConfig(ConfigFromOptions(o)) == o.
pomcpe::v1::PlannerConfig ConfigFromOptions(const PlannerOptions& options,
                                            const std::string& variant);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_PLANNER_CONFIG_H_
