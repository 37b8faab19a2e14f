// Copyright 2026 The pomcpe Authors.
//
// Tokens of the `.pomdp` format, as pomdp-solve's scanner.l defines them:
// integers `[0-9]+`; reals that start with a digit (`1.`, `0.5`, `1e-3`,
// `2.5E+4`; not `.5`); identifiers `[A-Za-z][A-Za-z0-9_-]*`, sixteen of them
// reserved; `:` `*` `+` `-`; `#` to the end of the line is a comment; space,
// tab, CR and LF separate tokens and carry no meaning, so an entry may span
// lines. Signs are tokens of their own: the grammar allows them only where a
// reward or the discount is expected, never before a probability.

#ifndef POMCPE_DOMAINS_POMDP_FILE_LEXER_H_
#define POMCPE_DOMAINS_POMDP_FILE_LEXER_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace pomcpe {
namespace pomdp_file {

enum class TokenKind : uint8_t {
  kEnd,
  kInteger,
  kReal,
  kIdentifier,
  kColon,
  kStar,
  kPlus,
  kMinus,
  // Reserved words.
  kDiscount,
  kValues,
  kStates,
  kActions,
  kObservations,
  kT,
  kO,
  kR,
  kUniform,
  kIdentity,
  kReward,
  kCost,
  kStart,
  kInclude,
  kExclude,
  kReset,
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  absl::string_view text;  // a view into the parsed text
  int line = 1;            // 1-based
  int column = 1;          // 1-based, in bytes
  double number = 0;       // kInteger and kReal
};

// How a token is named in error messages: "'states'", "integer 12", "end of file".
std::string Describe(const Token& token);

class Lexer {
 public:
  // `name` prefixes error messages; `text` must outlive the lexer.
  Lexer(absl::string_view text, absl::string_view name) : text_(text), name_(name) {}

  // Reads the next token into *token. INVALID_ARGUMENT for a character the
  // format does not have or a number that is not finite.
  absl::Status Next(Token* token);

  // "NAME:LINE:COLUMN: message" as INVALID_ARGUMENT.
  absl::Status ErrorAt(int line, int column, absl::string_view message) const;
  const std::string& name() const { return name_; }

 private:
  absl::string_view text_;
  std::string name_;
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
};

}  // namespace pomdp_file
}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_POMDP_FILE_LEXER_H_
