// Copyright 2026 The pomcpe Authors.
//
// A finite POMDP read from Tony Cassandra's `.pomdp` text format, the format
// pomdp-solve, SARSOP (APPL), POMDPs.jl's POMDPFiles and AI-Toolbox read.
// The grammar is pomdp-solve's (src/mdp/parser.y and scanner.l): a preamble
// (`discount`, `values`, `states`, `actions`, `observations`, any order), an
// optional `start`, then `T:`, `O:` and `R:` entries at every granularity with
// `*` wildcards, where a later entry overrides an earlier one.
//
// The result is validated (every T(a, s, .) and O(a, s', .) row sums to 1
// within a tolerance and is renormalised; names unique; indices in range) and
// stored sparse: T and O as compressed rows, R as the file's own ordered list
// of rules, because a single `R: * : * : * : * -1` stands for |A||S|^2|O|
// numbers. FileModel (file_model.h) compiles the rules into per-transition
// rewards for the planner's hot loop.
//
// Every error is INVALID_ARGUMENT "NAME:LINE:COLUMN: what was expected", and
// the parser never allocates more than the limits below allow: a file that
// declares 10^9 states is refused at that number. A load that
// PomdpLimits::interrupted stops ends with the status it gave.

#ifndef POMCPE_DOMAINS_POMDP_FILE_POMDP_H_
#define POMCPE_DOMAINS_POMDP_FILE_POMDP_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace pomcpe {

// Compressed sparse rows: row r holds columns col[row_start[r] .. row_start[r+1])
// in increasing order, with their (non-zero) values.
struct SparseRows {
  int64_t num_rows = 0;
  int64_t num_cols = 0;
  std::vector<int64_t> row_start;  // num_rows + 1 offsets
  std::vector<int32_t> col;
  std::vector<double> value;

  int64_t nonzeros() const { return static_cast<int64_t>(col.size()); }
  // Value at (r, c), 0 when absent. O(log row length).
  double At(int64_t r, int32_t c) const;
};

// One `R:` entry as written, its values already turned into rewards (negated
// under `values: cost`). -1 in a position is the wildcard `*`.
struct RewardRule {
  static constexpr int kAny = -1;
  enum class Shape : uint8_t {
    kSingle,  // R: a : s : s' : o  r          (1 value)
    kRow,     // R: a : s : s'  r_0 .. r_{O-1}  (|O| values, over o)
    kMatrix,  // R: a : s  |S| x |O| values     (rows s', columns o)
  };
  Shape shape = Shape::kSingle;
  int action = kAny;
  int state = kAny;
  int next_state = kAny;
  int observation = kAny;
  std::vector<double> values;
};

struct Pomdp {
  double discount = 1.0;
  bool values_are_costs = false;  // the file said `values: cost`

  // Names as declared; empty when the section gave a count.
  std::vector<std::string> state_names;
  std::vector<std::string> action_names;
  std::vector<std::string> observation_names;
  int num_states = 0;
  int num_actions = 0;
  int num_observations = 0;

  std::vector<double> start;  // dense, num_states entries, sums to 1
  SparseRows transition;      // row a * num_states + s, columns s'
  SparseRows observation;     // row a * num_states + s', columns o
  std::vector<RewardRule> rewards;  // in file order; the last match wins

  // The name of state/action/observation i: its declared name, or the index.
  std::string StateName(int s) const;
  std::string ActionName(int a) const;
  std::string ObservationName(int o) const;

  double T(int a, int s, int next) const {
    return transition.At(int64_t{a} * num_states + s, next);
  }
  double O(int a, int next, int o) const {
    return observation.At(int64_t{a} * num_states + next, o);
  }
  // R(a, s, s', o) by the file's rules (0 where none applies). O(#rules):
  // for tests and export; FileModel precomputes what the planner needs.
  double R(int a, int s, int next, int o) const;
};

// What loading a model may cost. Every limit is checked before the memory or
// the work it bounds is taken, and a load over one fails with
// INVALID_ARGUMENT naming the limit and its value. The defaults take every
// classic file (the largest, mit.pomdp, is 583 KB) with room to spare; a
// server derives its limits from the largest text it accepts (ForModelBytes).
struct PomdpLimits {
  int64_t max_file_bytes = int64_t{64} << 20;
  int max_states = 1 << 20;
  int max_actions = 1 << 14;
  int max_observations = 1 << 14;
  // |A| x |S| rows of T and of O.
  int64_t max_rows = int64_t{1} << 24;
  // Non-zero entries of T, and of O, held at any time while parsing.
  int64_t max_nonzeros = int64_t{20} << 20;
  // Matrix-element writes a file may ask for (a wildcard entry writes many):
  // bounds parse time.
  int64_t max_entry_writes = int64_t{400} << 20;
  // Numbers held by R rules.
  int64_t max_reward_values = int64_t{20} << 20;
  // Rewards that depend on the observation, once compiled: |O| numbers for
  // each transition whose reward does (FileModel).
  int64_t max_compiled_rewards = int64_t{20} << 20;
  // Element writes compiling the reward rules may take (the rules'
  // wildcards times the transitions they cover).
  int64_t max_compile_writes = int64_t{400} << 20;
  // Value iteration for the MDP rollout stops after this many
  // transition-entry updates in all (the policy so far is kept).
  int64_t max_value_iteration_work = int64_t{200} << 20;
  // pomdp-solve's EPSILON: a row whose sum is within this of 1 is accepted
  // (and renormalised); 1d.noisy.pomdp's rows sum to 0.999999.
  double sum_tolerance = 1e-5;
  // Asked every kPollWork units of work while loading (may be empty); a
  // non-OK answer ends the load with that status: the caller left, its
  // deadline passed, the server is stopping.
  std::function<absl::Status()> interrupted;
  static constexpr int64_t kPollWork = int64_t{1} << 16;

  // The limits for a server that accepts model texts of up to
  // `max_model_bytes`: a model may hold no more than such a text could
  // write out entry by entry. A non-zero T or O entry, a compiled reward or
  // a number of R takes at least 2 bytes to write ("1 "), a row of T or O
  // at least 8 ("T:0:5 1\n" names its row), so each limit is the text
  // size over that; the work limits allow 32 writes per byte (wildcards
  // cover many entries: tagavoid.pomdp's first T line writes 3.8 million
  // zeros), value iteration as many updates. Linear in max_model_bytes,
  // with a floor of 2^16 elements so that small settings still load small
  // wildcard models.
  static PomdpLimits ForModelBytes(int64_t max_model_bytes);
};

// Counts work against PomdpLimits::interrupted: Add(units) asks it after
// every kPollWork units and returns its answer.
class LoadProgress {
 public:
  explicit LoadProgress(const PomdpLimits& limits) : interrupted_(limits.interrupted) {}
  absl::Status Add(int64_t units) {
    pending_ += units;
    if (pending_ < PomdpLimits::kPollWork || !interrupted_) return absl::OkStatus();
    pending_ = 0;
    return interrupted_();
  }

 private:
  const std::function<absl::Status()>& interrupted_;
  int64_t pending_ = 0;
};

// Parses `text`; `name` (a path, or "<inline>") prefixes error messages.
absl::StatusOr<Pomdp> ParsePomdp(absl::string_view text, absl::string_view name,
                                 const PomdpLimits& limits = PomdpLimits());

// Reads `path` (refusing files over limits.max_file_bytes before reading them)
// and parses it. NOT_FOUND / PERMISSION_DENIED for a file that cannot be read.
absl::StatusOr<Pomdp> ReadPomdpFile(const std::string& path,
                                    const PomdpLimits& limits = PomdpLimits());

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_POMDP_FILE_POMDP_H_
