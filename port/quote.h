// Copyright 2026 The pomcpe Authors.
//
// How an error message or a log line quotes text that a client sent (a
// domain name, a parameter, a session id, an action name): a client must not
// be able to make the server's answer too big to send (gRPC refuses
// metadata over its limit, and the client then sees that error instead of
// ours), nor write a forged line into the server's log.

#ifndef POMCPE_PORT_QUOTE_H_
#define POMCPE_PORT_QUOTE_H_

#include <string>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace pomcpe {

// At most this many bytes of client text appear in a message.
inline constexpr size_t kQuotedBytes = 64;

// `text` in single quotes, C-escaped (no newline or control character gets
// through), cut after kQuotedBytes with its length said.
inline std::string Quote(absl::string_view text) {
  std::string out =
      absl::StrCat("'", absl::CHexEscape(text.substr(0, kQuotedBytes)), "'");
  if (text.size() > kQuotedBytes) absl::StrAppend(&out, " (cut; ", text.size(), " bytes)");
  return out;
}

}  // namespace pomcpe

#endif  // POMCPE_PORT_QUOTE_H_
