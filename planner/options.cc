// Copyright 2026 The pomcpe Authors.

#include "planner/options.h"

#include "absl/strings/str_cat.h"

namespace pomcpe {

absl::Status ApplyVariant(absl::string_view variant, PlannerOptions* o) {
  if (variant == "thesis") {
    o->k_threshold = 10;
    o->entropy_decay = EntropyDecay::kLog;
    o->entropy_gate = 0;
    o->entropy_gate_hard = false;
    o->entropy_discount = 1.0;
    o->entropy_gamma_discount = false;
    o->recommendation = Recommendation::kQ;
    o->shaping = 0;
    return absl::OkStatus();
  }
  if (variant == "default") {
    // PlannerOptions' field defaults are the default variant.
    const PlannerOptions defaults;
    o->k_threshold = defaults.k_threshold;
    o->entropy_decay = defaults.entropy_decay;
    o->entropy_gate = defaults.entropy_gate;
    o->entropy_gate_hard = defaults.entropy_gate_hard;
    o->entropy_discount = defaults.entropy_discount;
    o->entropy_gamma_discount = defaults.entropy_gamma_discount;
    o->recommendation = defaults.recommendation;
    o->shaping = defaults.shaping;
    return absl::OkStatus();
  }
  if (variant == "custom") return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "unknown variant '", variant, "'; allowed: default, thesis, custom"));
}

}  // namespace pomcpe
