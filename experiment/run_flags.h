// Copyright 2026 The pomcpe Authors.
//
// The command-line flags that describe a run of episodes (domain, planner
// options, budget, episode count, seed), shared by pomcpe-experiment and the
// CLI's `run`, so both accept the same flags with the same meaning.

#ifndef POMCPE_EXPERIMENT_RUN_FLAGS_H_
#define POMCPE_EXPERIMENT_RUN_FLAGS_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/flags/declare.h"
#include "absl/status/statusor.h"
#include "experiment/runner.h"

ABSL_DECLARE_FLAG(std::string, domain);
ABSL_DECLARE_FLAG(std::string, domain_plugins);
ABSL_DECLARE_FLAG(std::string, params);
ABSL_DECLARE_FLAG(uint64_t, seed);

namespace pomcpe {

// The run the flags describe. The variant is applied first, then every
// planner flag given explicitly on top of it. `threads` is left at its
// default: each binary has its own flag for it.
absl::StatusOr<ExperimentConfig> ExperimentConfigFromFlags();

}  // namespace pomcpe

#endif  // POMCPE_EXPERIMENT_RUN_FLAGS_H_
