// Copyright 2026 The pomcpe Authors.

#include "domains/pomdp_file/lexer.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/charconv.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pomcpe {
namespace pomdp_file {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsIdentifierChar(char c) { return IsLetter(c) || IsDigit(c) || c == '_' || c == '-'; }

constexpr std::pair<absl::string_view, TokenKind> kReserved[] = {
    {"discount", TokenKind::kDiscount},
    {"values", TokenKind::kValues},
    {"states", TokenKind::kStates},
    {"actions", TokenKind::kActions},
    {"observations", TokenKind::kObservations},
    {"T", TokenKind::kT},
    {"O", TokenKind::kO},
    {"R", TokenKind::kR},
    {"uniform", TokenKind::kUniform},
    {"identity", TokenKind::kIdentity},
    {"reward", TokenKind::kReward},
    {"cost", TokenKind::kCost},
    {"start", TokenKind::kStart},
    {"include", TokenKind::kInclude},
    {"exclude", TokenKind::kExclude},
    {"reset", TokenKind::kReset},
};

}  // namespace

std::string Describe(const Token& token) {
  switch (token.kind) {
    case TokenKind::kEnd:
      return "end of file";
    case TokenKind::kInteger:
      return absl::StrCat("integer ", token.text);
    case TokenKind::kReal:
      return absl::StrCat("number ", token.text);
    case TokenKind::kIdentifier:
      return absl::StrCat("name '", token.text, "'");
    default:
      return absl::StrCat("'", token.text, "'");
  }
}

absl::Status Lexer::ErrorAt(int line, int column, absl::string_view message) const {
  return absl::InvalidArgumentError(absl::StrCat(name_, ":", line, ":", column, ": ", message));
}

absl::Status Lexer::Next(Token* token) {
  // Skip whitespace and comments.
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++pos_;
      ++line_;
      line_start_ = pos_;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++pos_;
    } else if (c == '#') {
      // find() is memchr: a long comment costs microseconds, so a load
      // reaches the parser's next interruption check soon whatever the
      // comments hold.
      pos_ = std::min(text_.find('\n', pos_), text_.size());
    } else {
      break;
    }
  }
  token->line = line_;
  token->column = static_cast<int>(pos_ - line_start_) + 1;
  token->number = 0;
  if (pos_ >= text_.size()) {
    token->kind = TokenKind::kEnd;
    token->text = absl::string_view();
    return absl::OkStatus();
  }
  const size_t begin = pos_;
  const char c = text_[pos_];
  if (IsDigit(c)) {
    while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
    bool real = false;
    if (pos_ < text_.size() && text_[pos_] == '.') {
      real = true;
      ++pos_;
      while (pos_ < text_.size() && IsDigit(text_[pos_])) ++pos_;
    }
    // An exponent counts only when digits follow it ("1e" is 1 then a name).
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      size_t p = pos_ + 1;
      if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
      if (p < text_.size() && IsDigit(text_[p])) {
        real = true;
        while (p < text_.size() && IsDigit(text_[p])) ++p;
        pos_ = p;
      }
    }
    token->text = text_.substr(begin, pos_ - begin);
    token->kind = real ? TokenKind::kReal : TokenKind::kInteger;
    double value = 0;
    const absl::from_chars_result result =
        absl::from_chars(token->text.data(), token->text.data() + token->text.size(), value);
    if (result.ec != std::errc() || !std::isfinite(value)) {
      return ErrorAt(token->line, token->column,
                     absl::StrCat("number ", token->text, " is out of range"));
    }
    token->number = value;
    return absl::OkStatus();
  }
  if (IsLetter(c)) {
    while (pos_ < text_.size() && IsIdentifierChar(text_[pos_])) ++pos_;
    token->text = text_.substr(begin, pos_ - begin);
    token->kind = TokenKind::kIdentifier;
    for (const auto& [word, kind] : kReserved) {
      if (token->text == word) token->kind = kind;
    }
    return absl::OkStatus();
  }
  ++pos_;
  token->text = text_.substr(begin, 1);
  switch (c) {
    case ':':
      token->kind = TokenKind::kColon;
      return absl::OkStatus();
    case '*':
      token->kind = TokenKind::kStar;
      return absl::OkStatus();
    case '+':
      token->kind = TokenKind::kPlus;
      return absl::OkStatus();
    case '-':
      token->kind = TokenKind::kMinus;
      return absl::OkStatus();
    default:
      break;
  }
  const unsigned char byte = static_cast<unsigned char>(c);
  if (c == '.' && pos_ < text_.size() && IsDigit(text_[pos_])) {
    return ErrorAt(token->line, token->column,
                   "a number must start with a digit (write 0.5, not .5)");
  }
  if (byte >= 0x20 && byte < 0x7f) {
    return ErrorAt(token->line, token->column,
                   absl::StrCat("unexpected character '", token->text, "'"));
  }
  return ErrorAt(token->line, token->column,
                 absl::StrFormat("unexpected byte 0x%02x (the format is plain ASCII text "
                                 "outside comments)",
                                 byte));
}

}  // namespace pomdp_file
}  // namespace pomcpe
