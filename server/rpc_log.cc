// Copyright 2026 The pomcpe Authors.

#include "server/rpc_log.h"

#include <utility>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "port/model_fault.h"
#include "port/quote.h"
#include "port/status_reason.h"

namespace pomcpe {

bool RefusedAtALimit(const absl::Status& status) {
  return status.code() == absl::StatusCode::kResourceExhausted || IsAtServerLimit(status);
}

RpcLog::RpcLog(int verbosity, const char* method, std::string session, std::string store_name,
               std::FILE* out)
    : verbosity_(verbosity),
      method_(method),
      session_(std::move(session)),
      store_name_(std::move(store_name)),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

const absl::Status& RpcLog::Done(const absl::Status& status) {
  if (IsSessionStoreError(status)) {
    // The client's message names the store by its role; the operator's
    // names it by its path or address, in the same place.
    std::string message(status.message());
    const std::string role = "the server's session store";
    const std::string named = absl::StrCat("the session store ", store_name_);
    if (const size_t at = message.find(role); at != std::string::npos) {
      message.replace(at, role.size(), named);
    } else {
      message = absl::StrCat(named, ": ", message);
    }
    std::fprintf(out_, "store error: %s\n", absl::CHexEscape(message).c_str());
  }
  if (verbosity_ > 0 || RefusedAtALimit(status) || IsModelFault(status)) {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
            .count();
    std::fprintf(out_, "rpc method=%s session=%s code=%d duration_ms=%.3f%s%s\n", method_,
                 session_.empty() ? "-" : Quote(session_).c_str(), static_cast<int>(status.code()),
                 ms, status.ok() ? "" : " error=", absl::CHexEscape(status.message()).c_str());
  }
  return status;
}

}  // namespace pomcpe
