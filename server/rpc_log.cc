// Copyright 2026 The pomcpe Authors.

#include "server/rpc_log.h"

#include <utility>

#include "absl/strings/escaping.h"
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
    std::fprintf(out_, "session store error: %s: %s\n", store_name_.c_str(),
                 absl::CHexEscape(status.message()).c_str());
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
