// Copyright 2026 The pomcpe Authors.
//
// How an error message or a log line quotes text that a client sent (a
// domain name, a parameter, a session id, an action name): a client must not
// be able to make the server's answer too big to send (gRPC refuses
// metadata over its limit, and the client then sees that error instead of
// ours), nor write a forged line into the server's log. Quote cuts the
// client's text where a message names it; BoundForClient cuts a whole
// message, the net under every status the service sends.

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

// At most this many bytes of a status message reach a client: with gRPC's
// other headers it stays well inside the 8 KiB a client accepts for them.
inline constexpr size_t kStatusMessageBytes = 1024;

// `message` as a client may receive it: whole when it fits
// kStatusMessageBytes, else cut there (at a UTF-8 character's start) with
// its length said. The service passes every status through it, so that a
// message that forgot to Quote a client's text still fits.
inline std::string BoundForClient(absl::string_view message) {
  if (message.size() <= kStatusMessageBytes) return std::string(message);
  size_t end = kStatusMessageBytes;
  while (end > 0 && (static_cast<unsigned char>(message[end]) & 0xC0) == 0x80) --end;
  return absl::StrCat(message.substr(0, end), "... (cut; ", message.size(), " bytes)");
}

}  // namespace pomcpe

#endif  // POMCPE_PORT_QUOTE_H_
