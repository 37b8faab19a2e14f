// Copyright 2026 The pomcpe Authors.

#include "domains/pomdp_file/pomdp.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <system_error>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "port/status_reason.h"

namespace pomcpe {

double SparseRows::At(int64_t r, int32_t c) const {
  const auto begin = col.begin() + row_start[r];
  const auto end = col.begin() + row_start[r + 1];
  const auto it = std::lower_bound(begin, end, c);
  return it != end && *it == c ? value[it - col.begin()] : 0.0;
}

namespace {
std::string NameOf(const std::vector<std::string>& names, int i) {
  return i < static_cast<int>(names.size()) ? names[i] : absl::StrCat(i);
}
bool Matches(int pattern, int value) { return pattern == RewardRule::kAny || pattern == value; }
}  // namespace

std::string Pomdp::StateName(int s) const { return NameOf(state_names, s); }
std::string Pomdp::ActionName(int a) const { return NameOf(action_names, a); }
std::string Pomdp::ObservationName(int o) const { return NameOf(observation_names, o); }

double Pomdp::R(int a, int s, int next, int o) const {
  double r = 0;
  for (const RewardRule& rule : rewards) {
    if (!Matches(rule.action, a) || !Matches(rule.state, s)) continue;
    switch (rule.shape) {
      case RewardRule::Shape::kSingle:
        if (Matches(rule.next_state, next) && Matches(rule.observation, o)) r = rule.values[0];
        break;
      case RewardRule::Shape::kRow:
        if (Matches(rule.next_state, next)) r = rule.values[o];
        break;
      case RewardRule::Shape::kMatrix:
        r = rule.values[int64_t{next} * num_observations + o];
        break;
    }
  }
  return r;
}

PomdpLimits PomdpLimits::ForModelBytes(int64_t max_model_bytes) {
  constexpr int64_t kFloor = int64_t{1} << 16;
  const int64_t bytes = std::max<int64_t>(max_model_bytes, 0);
  const int64_t elements = std::max(kFloor, bytes / 2);
  PomdpLimits limits;
  limits.max_file_bytes = bytes;
  limits.max_rows = std::max(kFloor, bytes / 8);
  limits.max_nonzeros = elements;
  limits.max_reward_values = elements;
  limits.max_compiled_rewards = elements;
  limits.max_entry_writes = 64 * elements;
  limits.max_compile_writes = 64 * elements;
  limits.max_value_iteration_work = 64 * elements;
  // A state, action or observation costs a row or a column at least.
  limits.max_states = static_cast<int>(std::min<int64_t>(limits.max_states, limits.max_rows));
  return limits;
}

absl::StatusOr<Pomdp> ReadPomdpFile(const std::string& path, const PomdpLimits& limits) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  }
  if (!std::filesystem::is_regular_file(status)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a regular file"));
  }
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return absl::NotFoundError(absl::StrCat(path, ": ", error.message()));
  if (size > static_cast<uintmax_t>(limits.max_file_bytes)) {
    return AtServerLimit(absl::InvalidArgumentError(absl::StrCat(
        path, ": ", size, " bytes, more than the limit of ", limits.max_file_bytes)));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::PermissionDeniedError(absl::StrCat(path, ": cannot be read"));
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<size_t>(in.gcount()));
  return ParsePomdp(text, path, limits);
}

}  // namespace pomcpe
