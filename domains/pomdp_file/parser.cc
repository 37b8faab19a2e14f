// Copyright 2026 The pomcpe Authors.
//
// A recursive-descent reading of pomdp-solve's grammar (parser.y), one token
// of lookahead. Each entry is read whole (pattern, then every number it
// carries) before it is applied, so a malformed entry changes nothing and its
// error points at the token that broke it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "domains/pomdp_file/lexer.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/pomdp_file/row_store.h"
#include "port/status_reason.h"

namespace pomcpe {
namespace {

// Largest reward magnitude a file may give (see Parser::ParseNumbers).
constexpr double kMaxRewardMagnitude = 1e100;

using pomdp_file::Lexer;
using pomdp_file::RowStore;
using pomdp_file::Token;
using pomdp_file::TokenKind;

constexpr int kAny = RewardRule::kAny;

#define POMCPE_RETURN_IF_ERROR(expr)         \
  do {                                       \
    absl::Status status_ = (expr);           \
    if (!status_.ok()) return status_;       \
  } while (false)

enum class Space { kState, kAction, kObservation };

const char* SpaceName(Space space) {
  switch (space) {
    case Space::kState:
      return "state";
    case Space::kAction:
      return "action";
    case Space::kObservation:
      return "observation";
  }
  return "";
}

bool IsNumber(const Token& t) {
  return t.kind == TokenKind::kInteger || t.kind == TokenKind::kReal;
}

// A value range [lo, hi] from an index or the wildcard.
struct Range {
  int lo;
  int hi;
};
Range RangeOf(int index, int count) {
  return index == kAny ? Range{0, count - 1} : Range{index, index};
}

class Parser {
 public:
  Parser(absl::string_view text, absl::string_view name, const PomdpLimits& limits)
      : lexer_(text, name), limits_(limits), progress_(limits_) {}

  absl::StatusOr<Pomdp> Parse();

 private:
  absl::Status Advance() { return lexer_.Next(&tok_); }
  absl::Status Error(const Token& at, absl::string_view message) const {
    return lexer_.ErrorAt(at.line, at.column, message);
  }
  absl::Status ExpectColon(absl::string_view after);
  // `units` more work done at `at`; the interruption's status, located.
  absl::Status Work(const Token& at, int64_t units);

  absl::Status ParsePreamble();
  absl::Status ParseDeclaration(Space space);
  absl::Status CheckPreamble();
  absl::Status ParseStart();
  absl::Status ParseTransition();
  absl::Status ParseObservation();
  absl::Status ParseReward();
  absl::Status Finish();

  absl::Status ParseIndex(Space space, int* out);
  absl::Status ParseProbabilities(int64_t n, absl::string_view what,
                                  std::vector<double>* out);
  absl::Status ParseNumbers(int64_t n, absl::string_view what, std::vector<double>* out);
  absl::Status ParseSignedNumber(double* out);
  absl::Status LimitError(const Token& at, const RowStore& store, absl::string_view what);
  // T and O alike: rows (a, s) for a in `actions`, s in `states`. One entry
  // (column `col`, or every column for kAny), or a whole row.
  absl::Status SetEntry(RowStore& store, const char* matrix, const Token& head, Range actions,
                        Range states, int col, double value);
  absl::Status SetRows(RowStore& store, const char* matrix, const Token& head, Range actions,
                       Range states, absl::Span<const double> row);

  int Count(Space space) const {
    switch (space) {
      case Space::kState:
        return pomdp_.num_states;
      case Space::kAction:
        return pomdp_.num_actions;
      case Space::kObservation:
        return pomdp_.num_observations;
    }
    return 0;
  }

  Lexer lexer_;
  PomdpLimits limits_;
  LoadProgress progress_;
  Token tok_;
  Pomdp pomdp_;

  bool have_discount_ = false, have_values_ = false, have_states_ = false,
       have_actions_ = false, have_observations_ = false;
  absl::flat_hash_map<std::string, int> names_[3];

  std::unique_ptr<RowStore> transitions_;
  std::unique_ptr<RowStore> observations_;
  int64_t reward_values_ = 0;
};

absl::Status Parser::Work(const Token& at, int64_t units) {
  absl::Status status = progress_.Add(units);
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(status.message(), " (the model was loading, at ",
                                                  lexer_.name(), ":", at.line, ")"));
}

absl::Status Parser::ExpectColon(absl::string_view after) {
  if (tok_.kind != TokenKind::kColon) {
    return Error(tok_, absl::StrCat("expected ':' after ", after, ", found ", Describe(tok_)));
  }
  return Advance();
}

absl::StatusOr<Pomdp> Parser::Parse() {
  POMCPE_RETURN_IF_ERROR(Advance());
  POMCPE_RETURN_IF_ERROR(ParsePreamble());
  POMCPE_RETURN_IF_ERROR(CheckPreamble());
  POMCPE_RETURN_IF_ERROR(ParseStart());
  while (tok_.kind != TokenKind::kEnd) {
    POMCPE_RETURN_IF_ERROR(Work(tok_, 1));
    switch (tok_.kind) {
      case TokenKind::kT:
        POMCPE_RETURN_IF_ERROR(ParseTransition());
        break;
      case TokenKind::kO:
        POMCPE_RETURN_IF_ERROR(ParseObservation());
        break;
      case TokenKind::kR:
        POMCPE_RETURN_IF_ERROR(ParseReward());
        break;
      case TokenKind::kStart:
        return Error(tok_, "'start' must come right after the preamble, before any T, O or R");
      case TokenKind::kDiscount:
      case TokenKind::kValues:
      case TokenKind::kStates:
      case TokenKind::kActions:
      case TokenKind::kObservations:
        return Error(tok_, absl::StrCat(Describe(tok_),
                                        " belongs in the preamble, before 'start' and "
                                        "any T, O or R"));
      case TokenKind::kIdentifier:
        return Error(tok_, absl::StrCat("unknown keyword '", tok_.text,
                                        "' (expected 'T', 'O', 'R' or end of file)"));
      default:
        return Error(tok_, absl::StrCat("expected 'T', 'O', 'R' or end of file, found ",
                                        Describe(tok_)));
    }
  }
  POMCPE_RETURN_IF_ERROR(Finish());
  return std::move(pomdp_);
}

absl::Status Parser::ParsePreamble() {
  while (true) {
    const Token head = tok_;
    switch (tok_.kind) {
      case TokenKind::kDiscount: {
        if (have_discount_) return Error(head, "'discount' given twice");
        POMCPE_RETURN_IF_ERROR(Advance());
        POMCPE_RETURN_IF_ERROR(ExpectColon("'discount'"));
        const Token at = tok_;
        double d = 0;
        POMCPE_RETURN_IF_ERROR(ParseSignedNumber(&d));
        if (!(d >= 0 && d <= 1)) {
          return Error(at, absl::StrCat("discount must be in [0, 1], got ", d));
        }
        pomdp_.discount = d;
        have_discount_ = true;
        break;
      }
      case TokenKind::kValues:
        if (have_values_) return Error(head, "'values' given twice");
        POMCPE_RETURN_IF_ERROR(Advance());
        POMCPE_RETURN_IF_ERROR(ExpectColon("'values'"));
        if (tok_.kind != TokenKind::kReward && tok_.kind != TokenKind::kCost) {
          return Error(tok_, absl::StrCat("expected 'reward' or 'cost' after 'values:', found ",
                                          Describe(tok_)));
        }
        pomdp_.values_are_costs = tok_.kind == TokenKind::kCost;
        have_values_ = true;
        POMCPE_RETURN_IF_ERROR(Advance());
        break;
      case TokenKind::kStates:
        if (have_states_) return Error(head, "'states' given twice");
        POMCPE_RETURN_IF_ERROR(ParseDeclaration(Space::kState));
        have_states_ = true;
        break;
      case TokenKind::kActions:
        if (have_actions_) return Error(head, "'actions' given twice");
        POMCPE_RETURN_IF_ERROR(ParseDeclaration(Space::kAction));
        have_actions_ = true;
        break;
      case TokenKind::kObservations:
        if (have_observations_) return Error(head, "'observations' given twice");
        POMCPE_RETURN_IF_ERROR(ParseDeclaration(Space::kObservation));
        have_observations_ = true;
        break;
      case TokenKind::kIdentifier:
        return Error(tok_, absl::StrCat("unknown keyword '", tok_.text,
                                        "' (the preamble declares discount, values, states, "
                                        "actions and observations)"));
      default:
        return absl::OkStatus();
    }
  }
}

// states: N | name name ...
absl::Status Parser::ParseDeclaration(Space space) {
  const std::string section = absl::StrCat("'", SpaceName(space), "s'");
  POMCPE_RETURN_IF_ERROR(Advance());
  POMCPE_RETURN_IF_ERROR(ExpectColon(section));
  const int max = space == Space::kState    ? limits_.max_states
                  : space == Space::kAction ? limits_.max_actions
                                            : limits_.max_observations;
  int count = 0;
  std::vector<std::string>* names = space == Space::kState    ? &pomdp_.state_names
                                    : space == Space::kAction ? &pomdp_.action_names
                                                              : &pomdp_.observation_names;
  if (tok_.kind == TokenKind::kInteger) {
    if (tok_.number < 1 || tok_.number > max) {
      return AtServerLimit(Error(tok_, absl::StrCat("the number of ", SpaceName(space),
                                                    "s must be in [1, ", max, "], got ",
                                                    tok_.text)));
    }
    count = static_cast<int>(tok_.number);
    POMCPE_RETURN_IF_ERROR(Advance());
  } else if (tok_.kind == TokenKind::kIdentifier) {
    auto& index = names_[static_cast<int>(space)];
    while (tok_.kind == TokenKind::kIdentifier) {
      if (count >= max) {
        return Error(tok_, absl::StrCat("more than ", max, " ", SpaceName(space), "s"));
      }
      std::string name(tok_.text);
      if (!index.emplace(name, count).second) {
        return Error(tok_, absl::StrCat("duplicate ", SpaceName(space), " name '", name, "'"));
      }
      names->push_back(std::move(name));
      ++count;
      POMCPE_RETURN_IF_ERROR(Advance());
    }
  } else {
    return Error(tok_, absl::StrCat("expected a count or a list of names after ", section,
                                    ":, found ", Describe(tok_)));
  }
  switch (space) {
    case Space::kState:
      pomdp_.num_states = count;
      break;
    case Space::kAction:
      pomdp_.num_actions = count;
      break;
    case Space::kObservation:
      pomdp_.num_observations = count;
      break;
  }
  return absl::OkStatus();
}

absl::Status Parser::CheckPreamble() {
  const char* missing = !have_states_         ? "states"
                        : !have_actions_      ? "actions"
                        : !have_observations_ ? "observations"
                        : !have_discount_     ? "discount"
                        : !have_values_       ? "values"
                                              : nullptr;
  if (missing != nullptr) {
    std::string message = absl::StrCat("the preamble has no '", missing, ":' (found ",
                                       Describe(tok_), "; the preamble declares discount, "
                                       "values, states, actions and observations first)");
    if (!have_observations_ && have_states_ && have_actions_) {
      absl::StrAppend(&message, "; a file without observations is an MDP, which pomcpe "
                                "does not plan in");
    }
    return Error(tok_, message);
  }
  const int64_t rows = int64_t{pomdp_.num_actions} * pomdp_.num_states;
  if (rows > limits_.max_rows) {
    return AtServerLimit(Error(tok_, absl::StrCat(pomdp_.num_actions, " actions x ",
                                                  pomdp_.num_states, " states = ", rows,
                                                  " rows of T, more than the limit of ",
                                                  limits_.max_rows)));
  }
  transitions_ = std::make_unique<RowStore>(rows, pomdp_.num_states, limits_.max_nonzeros,
                                            limits_.max_entry_writes);
  observations_ = std::make_unique<RowStore>(rows, pomdp_.num_observations,
                                             limits_.max_nonzeros, limits_.max_entry_writes);
  return absl::OkStatus();
}

absl::Status Parser::ParseStart() {
  const int n = pomdp_.num_states;
  pomdp_.start.assign(n, 1.0 / n);  // no 'start': uniform, as pomdp-solve does
  if (tok_.kind != TokenKind::kStart) return absl::OkStatus();
  const Token head = tok_;
  POMCPE_RETURN_IF_ERROR(Advance());
  if (tok_.kind == TokenKind::kInclude || tok_.kind == TokenKind::kExclude) {
    const bool include = tok_.kind == TokenKind::kInclude;
    const std::string what = include ? "'start include'" : "'start exclude'";
    POMCPE_RETURN_IF_ERROR(Advance());
    POMCPE_RETURN_IF_ERROR(ExpectColon(what));
    std::vector<double> mark(n, include ? 0.0 : 1.0);
    int listed = 0;
    while (tok_.kind == TokenKind::kInteger || tok_.kind == TokenKind::kIdentifier ||
           tok_.kind == TokenKind::kStar) {
      int s = 0;
      POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kState, &s));
      const Range r = RangeOf(s, n);
      for (int i = r.lo; i <= r.hi; ++i) mark[i] = include ? 1.0 : 0.0;
      ++listed;
    }
    if (listed == 0) {
      return Error(tok_, absl::StrCat("expected at least one state after ", what, ":, found ",
                                      Describe(tok_)));
    }
    double total = 0;
    for (double m : mark) total += m;
    if (total == 0) return Error(head, absl::StrCat(what, " leaves no state to start in"));
    for (int i = 0; i < n; ++i) pomdp_.start[i] = mark[i] / total;
    return absl::OkStatus();
  }
  POMCPE_RETURN_IF_ERROR(ExpectColon("'start'"));
  if (tok_.kind == TokenKind::kUniform) return Advance();  // already uniform
  if (tok_.kind == TokenKind::kIdentifier) {
    int s = 0;
    POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kState, &s));
    if (s == kAny) return absl::OkStatus();
    if (tok_.kind == TokenKind::kIdentifier || tok_.kind == TokenKind::kInteger) {
      return Error(tok_, "'start:' takes one state name; for several, write "
                         "'start include: NAME NAME ...'");
    }
    std::fill(pomdp_.start.begin(), pomdp_.start.end(), 0.0);
    pomdp_.start[s] = 1.0;
    return absl::OkStatus();
  }
  if (!IsNumber(tok_)) {
    return Error(tok_, absl::StrCat("expected a start distribution after 'start:' ("
                                    "'uniform', a state name, or ", n, " probabilities), found ",
                                    Describe(tok_)));
  }
  const Token first = tok_;
  std::vector<double> p;
  POMCPE_RETURN_IF_ERROR(ParseProbabilities(n, "the start distribution", &p));
  double total = 0;
  for (double v : p) total += v;
  if (std::abs(total - 1) > limits_.sum_tolerance) {
    return Error(first, absl::StrCat("the start distribution sums to ", total,
                                     " (must be 1 within ", limits_.sum_tolerance, ")"));
  }
  for (int i = 0; i < n; ++i) pomdp_.start[i] = p[i] / total;
  return absl::OkStatus();
}

absl::Status Parser::ParseIndex(Space space, int* out) {
  const int count = Count(space);
  if (tok_.kind == TokenKind::kStar) {
    *out = kAny;
    return Advance();
  }
  if (tok_.kind == TokenKind::kInteger) {
    if (tok_.number >= count) {
      return Error(tok_, absl::StrCat(SpaceName(space), " ", tok_.text, " is out of range: ",
                                      "there are ", count, " ", SpaceName(space), "s (0 to ",
                                      count - 1, ")"));
    }
    *out = static_cast<int>(tok_.number);
    return Advance();
  }
  if (tok_.kind == TokenKind::kIdentifier) {
    const auto& index = names_[static_cast<int>(space)];
    auto it = index.find(tok_.text);
    if (it == index.end()) {
      if (index.empty()) {
        return Error(tok_, absl::StrCat("unknown ", SpaceName(space), " '", tok_.text, "': ",
                                        SpaceName(space), "s were declared as a count, so ",
                                        "they are numbers 0 to ", count - 1));
      }
      return Error(tok_, absl::StrCat("unknown ", SpaceName(space), " '", tok_.text, "'"));
    }
    *out = it->second;
    return Advance();
  }
  return Error(tok_, absl::StrCat("expected ", space == Space::kAction ? "an " : "a ",
                                  SpaceName(space), " (a name, a number or '*'), found ",
                                  Describe(tok_)));
}

absl::Status Parser::ParseProbabilities(int64_t n, absl::string_view what,
                                        std::vector<double>* out) {
  out->clear();
  while (IsNumber(tok_) || tok_.kind == TokenKind::kMinus || tok_.kind == TokenKind::kPlus) {
    if (tok_.kind != TokenKind::kInteger && tok_.kind != TokenKind::kReal) {
      return Error(tok_, absl::StrCat("a probability cannot carry a sign; found ",
                                      Describe(tok_), " in ", what));
    }
    if (static_cast<int64_t>(out->size()) == n) {
      return Error(tok_, absl::StrCat("too many entries: ", what, " takes ", n,
                                      n == 1 ? " probability" : " probabilities"));
    }
    if (tok_.number > 1) {
      return Error(tok_, absl::StrCat("probability ", tok_.text, " is greater than 1"));
    }
    out->push_back(tok_.number);
    POMCPE_RETURN_IF_ERROR(Advance());
  }
  if (static_cast<int64_t>(out->size()) < n) {
    return Error(tok_, absl::StrCat("expected ", n, n == 1 ? " probability" : " probabilities",
                                    " for ", what, ", found ", out->size(), " and then ",
                                    Describe(tok_)));
  }
  return absl::OkStatus();
}

absl::Status Parser::ParseSignedNumber(double* out) {
  double sign = 1;
  if (tok_.kind == TokenKind::kMinus || tok_.kind == TokenKind::kPlus) {
    sign = tok_.kind == TokenKind::kMinus ? -1 : 1;
    POMCPE_RETURN_IF_ERROR(Advance());
  }
  if (!IsNumber(tok_)) {
    return Error(tok_, absl::StrCat("expected a number, found ", Describe(tok_)));
  }
  *out = sign * tok_.number;
  return Advance();
}

absl::Status Parser::ParseNumbers(int64_t n, absl::string_view what,
                                  std::vector<double>* out) {
  out->clear();
  while (IsNumber(tok_) || tok_.kind == TokenKind::kMinus || tok_.kind == TokenKind::kPlus) {
    if (static_cast<int64_t>(out->size()) == n) {
      return Error(tok_, absl::StrCat("too many entries: ", what, " takes ", n,
                                      n == 1 ? " number" : " numbers"));
    }
    if (reward_values_ + static_cast<int64_t>(out->size()) >= limits_.max_reward_values) {
      return AtServerLimit(Error(tok_, absl::StrCat("more than ", limits_.max_reward_values,
                                                    " reward values in the file")));
    }
    const Token at = tok_;
    double v = 0;
    POMCPE_RETURN_IF_ERROR(ParseSignedNumber(&v));
    // A finite reward can still break the planner: the reward range (its
    // exploration constant) and discounted sums over 10^5 steps must stay
    // finite, or every Q becomes inf or NaN.
    if (!(std::abs(v) <= kMaxRewardMagnitude)) {
      return Error(at, absl::StrCat("reward ", v, " is beyond +-", kMaxRewardMagnitude,
                                    ", where the planner's sums of rewards would overflow"));
    }
    out->push_back(v);
  }
  if (static_cast<int64_t>(out->size()) < n) {
    return Error(tok_, absl::StrCat("expected ", n, n == 1 ? " number" : " numbers", " for ",
                                    what, ", found ", out->size(), " and then ",
                                    Describe(tok_)));
  }
  return absl::OkStatus();
}

absl::Status Parser::LimitError(const Token& at, const RowStore& store,
                                absl::string_view what) {
  if (store.nonzeros_exhausted()) {
    return AtServerLimit(Error(at, absl::StrCat(what, " would hold more than ",
                                                limits_.max_nonzeros,
                                                " non-zero probabilities (the limit)")));
  }
  return AtServerLimit(Error(at, absl::StrCat("the file asks for more than ",
                                              limits_.max_entry_writes,
                                              " matrix-entry writes (the limit); wildcard "
                                              "entries over large state sets write many")));
}

absl::Status Parser::SetEntry(RowStore& store, const char* matrix, const Token& head,
                              Range actions, Range states, int col, double value) {
  const int64_t n = pomdp_.num_states;
  for (int a = actions.lo; a <= actions.hi; ++a) {
    for (int st = states.lo; st <= states.hi; ++st) {
      const int64_t row = a * n + st;
      const bool ok = col == kAny ? store.Fill(row, value, head.line, head.column)
                                  : store.Set(row, col, value, head.line, head.column);
      if (!ok) return LimitError(head, store, matrix);
      POMCPE_RETURN_IF_ERROR(Work(head, col == kAny ? store.num_cols() : 1));
    }
  }
  return absl::OkStatus();
}

absl::Status Parser::SetRows(RowStore& store, const char* matrix, const Token& head,
                             Range actions, Range states, absl::Span<const double> row) {
  const int64_t n = pomdp_.num_states;
  for (int a = actions.lo; a <= actions.hi; ++a) {
    for (int st = states.lo; st <= states.hi; ++st) {
      if (!store.Replace(a * n + st, row, head.line, head.column)) {
        return LimitError(head, store, matrix);
      }
      POMCPE_RETURN_IF_ERROR(Work(head, static_cast<int64_t>(row.size())));
    }
  }
  return absl::OkStatus();
}

// T: a : s : s' p | T: a : s (uniform | reset | p...) | T: a (uniform | identity | p...)
absl::Status Parser::ParseTransition() {
  const Token head = tok_;
  POMCPE_RETURN_IF_ERROR(Advance());
  POMCPE_RETURN_IF_ERROR(ExpectColon("'T'"));
  const int n = pomdp_.num_states;
  int a = 0, s = 0, next = 0;
  POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kAction, &a));
  const Range ra = RangeOf(a, pomdp_.num_actions);
  RowStore& store = *transitions_;
  std::vector<double> values;
  if (tok_.kind == TokenKind::kColon) {
    POMCPE_RETURN_IF_ERROR(Advance());
    POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kState, &s));
    const Range rs = RangeOf(s, n);
    if (tok_.kind == TokenKind::kColon) {  // one entry
      POMCPE_RETURN_IF_ERROR(Advance());
      POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kState, &next));
      POMCPE_RETURN_IF_ERROR(ParseProbabilities(1, "'T: a : s : s''", &values));
      return SetEntry(store, "T", head, ra, rs, next, values[0]);
    }
    // One row per (a, s).
    if (tok_.kind == TokenKind::kUniform) {
      values.assign(n, 1.0 / n);
      POMCPE_RETURN_IF_ERROR(Advance());
    } else if (tok_.kind == TokenKind::kReset) {
      values = pomdp_.start;
      POMCPE_RETURN_IF_ERROR(Advance());
    } else if (tok_.kind == TokenKind::kIdentity) {
      return Error(tok_, "'identity' is a whole matrix: write 'T: a identity'");
    } else {
      POMCPE_RETURN_IF_ERROR(ParseProbabilities(n, "the row 'T: a : s'", &values));
    }
    return SetRows(store, "T", head, ra, rs, values);
  }
  // A whole |S| x |S| matrix per action.
  enum { kDense, kUniform, kIdentity } form = kDense;
  if (tok_.kind == TokenKind::kUniform) {
    form = kUniform;
    POMCPE_RETURN_IF_ERROR(Advance());
  } else if (tok_.kind == TokenKind::kIdentity) {
    form = kIdentity;
    POMCPE_RETURN_IF_ERROR(Advance());
  } else if (tok_.kind == TokenKind::kReset) {
    return Error(tok_, "'reset' sets one row: write 'T: a : s reset'");
  } else {
    POMCPE_RETURN_IF_ERROR(
        ParseProbabilities(int64_t{n} * n, "the matrix 'T: a' (|S| x |S|)", &values));
  }
  std::vector<double> row(n);
  for (int ai = ra.lo; ai <= ra.hi; ++ai) {
    for (int si = 0; si < n; ++si) {
      absl::Span<const double> dense;
      if (form == kDense) {
        dense = absl::MakeConstSpan(values).subspan(int64_t{si} * n, n);
      } else {
        std::fill(row.begin(), row.end(), form == kUniform ? 1.0 / n : 0.0);
        if (form == kIdentity) row[si] = 1;
        dense = row;
      }
      if (!store.Replace(int64_t{ai} * n + si, dense, head.line, head.column)) {
        return LimitError(head, store, "T");
      }
    }
  }
  return absl::OkStatus();
}

// O: a : s' : o p | O: a : s' (uniform | p...) | O: a (uniform | p...)
absl::Status Parser::ParseObservation() {
  const Token head = tok_;
  POMCPE_RETURN_IF_ERROR(Advance());
  POMCPE_RETURN_IF_ERROR(ExpectColon("'O'"));
  const int n = pomdp_.num_states;
  const int m = pomdp_.num_observations;
  int a = 0, next = 0, o = 0;
  POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kAction, &a));
  const Range ra = RangeOf(a, pomdp_.num_actions);
  RowStore& store = *observations_;
  std::vector<double> values;
  auto reject_special = [&]() -> absl::Status {
    if (tok_.kind == TokenKind::kReset) {
      return Error(tok_, "'reset' applies to transitions only ('T: a : s reset')");
    }
    if (tok_.kind == TokenKind::kIdentity) {
      return Error(tok_, "'identity' applies to transitions only ('T: a identity')");
    }
    return absl::OkStatus();
  };
  if (tok_.kind == TokenKind::kColon) {
    POMCPE_RETURN_IF_ERROR(Advance());
    POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kState, &next));
    const Range rn = RangeOf(next, n);
    if (tok_.kind == TokenKind::kColon) {
      POMCPE_RETURN_IF_ERROR(Advance());
      POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kObservation, &o));
      POMCPE_RETURN_IF_ERROR(ParseProbabilities(1, "'O: a : s' : o'", &values));
      return SetEntry(store, "O", head, ra, rn, o, values[0]);
    }
    POMCPE_RETURN_IF_ERROR(reject_special());
    if (tok_.kind == TokenKind::kUniform) {
      values.assign(m, 1.0 / m);
      POMCPE_RETURN_IF_ERROR(Advance());
    } else {
      POMCPE_RETURN_IF_ERROR(ParseProbabilities(m, "the row 'O: a : s''", &values));
    }
    return SetRows(store, "O", head, ra, rn, values);
  }
  POMCPE_RETURN_IF_ERROR(reject_special());
  const bool uniform = tok_.kind == TokenKind::kUniform;
  if (uniform) {
    values.assign(m, 1.0 / m);
    POMCPE_RETURN_IF_ERROR(Advance());
  } else {
    POMCPE_RETURN_IF_ERROR(
        ParseProbabilities(int64_t{n} * m, "the matrix 'O: a' (|S| x |O|)", &values));
  }
  for (int ai = ra.lo; ai <= ra.hi; ++ai) {
    for (int si = 0; si < n; ++si) {
      absl::Span<const double> dense = absl::MakeConstSpan(values);
      if (!uniform) dense = dense.subspan(int64_t{si} * m, m);
      if (!store.Replace(int64_t{ai} * n + si, dense, head.line, head.column)) {
        return LimitError(head, store, "O");
      }
    }
  }
  return absl::OkStatus();
}

// R: a : s : s' : o r | R: a : s : s' r... (|O|) | R: a : s r... (|S| x |O|)
absl::Status Parser::ParseReward() {
  POMCPE_RETURN_IF_ERROR(Advance());
  POMCPE_RETURN_IF_ERROR(ExpectColon("'R'"));
  RewardRule rule;
  POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kAction, &rule.action));
  if (tok_.kind != TokenKind::kColon) {
    return Error(tok_, absl::StrCat("expected ':' and a state after 'R: a', found ",
                                    Describe(tok_),
                                    " ('R: a' followed by a matrix is the MDP form)"));
  }
  POMCPE_RETURN_IF_ERROR(Advance());
  POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kState, &rule.state));
  const int64_t n = pomdp_.num_states;
  const int64_t m = pomdp_.num_observations;
  if (tok_.kind == TokenKind::kColon) {
    POMCPE_RETURN_IF_ERROR(Advance());
    POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kState, &rule.next_state));
    if (tok_.kind == TokenKind::kColon) {
      POMCPE_RETURN_IF_ERROR(Advance());
      POMCPE_RETURN_IF_ERROR(ParseIndex(Space::kObservation, &rule.observation));
      rule.shape = RewardRule::Shape::kSingle;
      POMCPE_RETURN_IF_ERROR(ParseNumbers(1, "'R: a : s : s' : o'", &rule.values));
    } else {
      rule.shape = RewardRule::Shape::kRow;
      POMCPE_RETURN_IF_ERROR(ParseNumbers(m, "the row 'R: a : s : s'' (|O| values)",
                                          &rule.values));
    }
  } else {
    rule.shape = RewardRule::Shape::kMatrix;
    POMCPE_RETURN_IF_ERROR(
        ParseNumbers(n * m, "the matrix 'R: a : s' (|S| x |O| values)", &rule.values));
  }
  if (pomdp_.values_are_costs) {
    for (double& v : rule.values) v = -v;
  }
  reward_values_ += static_cast<int64_t>(rule.values.size());
  pomdp_.rewards.push_back(std::move(rule));
  return absl::OkStatus();
}

// Every row of T and O must sum to 1 within the tolerance; rows are
// renormalised so that sampling sees exact distributions.
absl::Status Parser::Finish() {
  const int n = pomdp_.num_states;
  const int64_t rows = int64_t{pomdp_.num_actions} * n;
  const Token end = tok_;
  for (int which = 0; which < 2; ++which) {
    const RowStore& store = which == 0 ? *transitions_ : *observations_;
    const char* matrix = which == 0 ? "T" : "O";
    const char* state_role = which == 0 ? "state" : "next state";
    std::vector<double> scale(rows, 1.0);  // each row's sum
    std::vector<std::pair<int32_t, double>> by_column;
    for (int64_t r = 0; r < rows; ++r) {
      POMCPE_RETURN_IF_ERROR(Work(end, 1));
      const int a = static_cast<int>(r / n);
      const int s = static_cast<int>(r % n);
      const RowStore::Row* row = store.Find(r);
      double total = 0;
      if (row != nullptr) {
        // Summed in column order: the hash map's order changes from one
        // process to the next, and with it the sum's last bit, which every
        // probability of the row is divided by.
        by_column.assign(row->entries.begin(), row->entries.end());
        std::sort(by_column.begin(), by_column.end());
        for (const auto& [c, v] : by_column) total += v;
      }
      if (std::abs(total - 1) <= limits_.sum_tolerance) {
        scale[r] = total;
        continue;
      }
      const std::string where =
          absl::StrCat(matrix, "(action ", pomdp_.ActionName(a), ", ", state_role, " ",
                       pomdp_.StateName(s), ", .)");
      if (row == nullptr) {
        return lexer_.ErrorAt(end.line, end.column,
                              absl::StrCat(where, " is never given: every row must sum to 1"));
      }
      return lexer_.ErrorAt(row->line, row->column,
                            absl::StrCat(where, " sums to ", total, " (must be 1 within ",
                                         limits_.sum_tolerance,
                                         "); the row was last written by this entry"));
    }
    (which == 0 ? pomdp_.transition : pomdp_.observation) = store.ToSparseRows(scale);
  }
  transitions_.reset();
  observations_.reset();
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Pomdp> ParsePomdp(absl::string_view text, absl::string_view name,
                                 const PomdpLimits& limits) {
  if (static_cast<int64_t>(text.size()) > limits.max_file_bytes) {
    return AtServerLimit(absl::InvalidArgumentError(
        absl::StrCat(name, ":1:1: the model is ", text.size(), " bytes, more than the limit of ",
                     limits.max_file_bytes)));
  }
  Parser parser(text, name, limits);
  return parser.Parse();
}

}  // namespace pomcpe
