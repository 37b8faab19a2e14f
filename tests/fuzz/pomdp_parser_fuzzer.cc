// Copyright 2026 The pomcpe Authors.
//
// libFuzzer target for the .pomdp parser (build: scripts/fuzz, or CMake with
// -DPOMCPE_FUZZ=ON and clang). Any input must give a model or
// INVALID_ARGUMENT with "fuzz:LINE:COLUMN: ", never a crash, a sanitizer
// report or an exception. A model that parses must also be usable: its rows
// sum to 1, it steps, and its export parses back to the same probabilities.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "domains/pomdp_file/file_model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/pomdp_file/writer.h"

namespace {

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant failed: %s\n", what);
    std::abort();
  }
}

void CheckRows(const pomcpe::SparseRows& rows) {
  for (int64_t r = 0; r < rows.num_rows; ++r) {
    double total = 0;
    for (int64_t k = rows.row_start[r]; k < rows.row_start[r + 1]; ++k) {
      Check(rows.value[k] > 0 && rows.col[k] >= 0 && rows.col[k] < rows.num_cols, "entry");
      total += rows.value[k];
    }
    Check(std::abs(total - 1) < 1e-9, "row sums to 1");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Small limits keep each input fast; the limits themselves are under test.
  pomcpe::PomdpLimits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_states = 512;
  limits.max_actions = 64;
  limits.max_observations = 64;
  limits.max_rows = 4096;
  limits.max_nonzeros = 1 << 16;
  limits.max_entry_writes = 1 << 20;
  limits.max_reward_values = 1 << 16;
  const std::string text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<pomcpe::Pomdp> pomdp = pomcpe::ParsePomdp(text, "fuzz", limits);
  if (!pomdp.ok()) {
    Check(pomdp.status().code() == absl::StatusCode::kInvalidArgument, "INVALID_ARGUMENT");
    Check(pomdp.status().message().substr(0, 5) == "fuzz:", "error names the input");
    return 0;
  }
  CheckRows(pomdp->transition);
  CheckRows(pomdp->observation);
  pomcpe::FileModelOptions options;
  options.limits.max_compile_writes = 1 << 20;
  options.mdp_rollout = true;
  options.limits.max_value_iteration_work = 1 << 16;
  options.limits.max_compiled_rewards = 1 << 16;
  absl::StatusOr<std::unique_ptr<pomcpe::FileModel>> model =
      pomcpe::FileModel::Create(*pomdp, options);
  if (!model.ok()) return 0;
  pomcpe::Rng rng(size);
  pomcpe::State s = (*model)->SampleInitialState(rng);
  for (int i = 0; i < 16; ++i) {
    const int a = static_cast<int>(rng.Uniform((*model)->num_actions()));
    Check((*model)->RolloutAction(s, 0, rng) < (*model)->num_actions(), "rollout action");
    const pomcpe::StepResult r = (*model)->Step(s, a, rng);
    Check(r.observation >= 0 && r.observation < (*model)->num_observations(), "observation");
    Check(r.reward >= (*model)->min_reward() && r.reward <= (*model)->max_reward(), "reward range");
    s = r.next;
  }
  // Export and read back.
  absl::StatusOr<std::string> exported = pomcpe::WritePomdp(**model, "fuzz");
  Check(exported.ok(), "a parsed model exports");
  pomcpe::PomdpLimits loose;
  loose.max_states = limits.max_states;
  absl::StatusOr<pomcpe::Pomdp> again = pomcpe::ParsePomdp(*exported, "export", loose);
  Check(again.ok(), "an export parses");
  for (int a = 0; a < pomdp->num_actions; ++a) {
    for (int i = 0; i < pomdp->num_states; ++i) {
      for (int j = 0; j < pomdp->num_states; ++j) {
        Check(std::abs(pomdp->T(a, i, j) - again->T(a, i, j)) < 1e-9, "T survives export");
      }
    }
  }
  return 0;
}
