// Copyright 2026 The pomcpe Authors.

#include "server/call_deadline.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace pomcpe {

absl::Time CallEnd(std::chrono::system_clock::time_point deadline) {
  if (deadline == std::chrono::system_clock::time_point::max()) return absl::InfiniteFuture();
  return absl::FromChrono(deadline);
}

absl::Time CallEnd(const grpc::ServerContext& context) { return CallEnd(context.deadline()); }

absl::Time SearchDeadline(absl::Time call_end, absl::Time now, absl::Duration margin) {
  if (call_end == absl::InfiniteFuture()) return call_end;
  margin = std::min(margin, (call_end - now) / 5);
  return call_end - std::max(margin, absl::ZeroDuration());
}

absl::Time SearchDeadline(const grpc::ServerContext& context, absl::Duration margin) {
  return SearchDeadline(CallEnd(context), absl::Now(), margin);
}

absl::Status Late(const grpc::ServerContext& context, absl::string_view during,
                  absl::string_view outcome) {
  if (context.deadline() <= std::chrono::system_clock::now()) {
    return absl::DeadlineExceededError(
        absl::StrCat("the call's deadline passed ", during, "; ", outcome));
  }
  if (context.IsCancelled()) {
    return absl::CancelledError(absl::StrCat("the caller cancelled the call ", during));
  }
  return absl::OkStatus();
}

bool Starved(const Budget& budget, int64_t simulations, absl::Duration on_core) {
  if (budget.simulations > 0 && simulations >= budget.simulations) return false;
  return budget.time > absl::ZeroDuration() && on_core < budget.time / 2;
}

}  // namespace pomcpe
