// Copyright 2026 The pomcpe Authors.
//
// Why a status is what it is, carried with it (as absl::Status payloads)
// rather than told from its message text, for what the service decides
// about every failed call:
//
//  - a refusal at one of the server's limits (--max_budget, --max_sessions,
//    a .pomdp file's size limits, ...): the service logs every such
//    refusal, at any verbosity, so that an operator sees what clients ask
//    beyond them;
//  - a failure of the session store: logged with the store's name (its
//    path or address), which the client's message never holds.
//
// A status rewritten with more context keeps its reasons through
// Rewrapped. Header-only: the domains, the store and the server all mark
// their statuses with it.

#ifndef POMCPE_PORT_STATUS_REASON_H_
#define POMCPE_PORT_STATUS_REASON_H_

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace pomcpe {

inline constexpr absl::string_view kServerLimitPayload = "type.pomcpe.dev/server_limit";
inline constexpr absl::string_view kSessionStorePayload = "type.pomcpe.dev/session_store";

// `status` marked as a refusal at one of the server's limits.
inline absl::Status AtServerLimit(absl::Status status) {
  if (!status.ok()) status.SetPayload(kServerLimitPayload, absl::Cord());
  return status;
}
inline bool IsAtServerLimit(const absl::Status& status) {
  return status.GetPayload(kServerLimitPayload).has_value();
}

// A failure of the session store (store/session_store.h). Its message
// names the store by its role ("the server's session store"), never by
// its path or address: a client may read it; the server logs it with the
// store's name.
inline absl::Status MarkSessionStore(absl::Status status) {
  if (!status.ok()) status.SetPayload(kSessionStorePayload, absl::Cord());
  return status;
}
inline absl::Status SessionStoreError(absl::StatusCode code, absl::string_view message) {
  return MarkSessionStore(absl::Status(code, message));
}
inline bool IsSessionStoreError(const absl::Status& status) {
  return status.GetPayload(kSessionStorePayload).has_value();
}

// A status of `code` whose message is `prefix` followed by `why`'s, with
// `why`'s reasons: for a status rewritten with more context.
inline absl::Status Rewrapped(absl::StatusCode code, absl::string_view prefix,
                              const absl::Status& why) {
  absl::Status out(code, absl::StrCat(prefix, why.message()));
  why.ForEachPayload(
      [&](absl::string_view url, const absl::Cord& payload) { out.SetPayload(url, payload); });
  return out;
}

// `why` with `suffix` after its message, its code and reasons kept.
inline absl::Status Extended(const absl::Status& why, absl::string_view suffix) {
  absl::Status out(why.code(), absl::StrCat(why.message(), suffix));
  why.ForEachPayload(
      [&](absl::string_view url, const absl::Cord& payload) { out.SetPayload(url, payload); });
  return out;
}

}  // namespace pomcpe

#endif  // POMCPE_PORT_STATUS_REASON_H_
