// Copyright 2026 The pomcpe Authors.
//
// A SessionStore that counts what it is asked: each operation of the store
// it wraps, by name and status code, and its latency, into the server's
// metrics (pomcpe_store_operations_total{operation, code},
// pomcpe_store_operation_duration_seconds{operation}). Thread safety: that
// of the wrapped store.

#ifndef POMCPE_SERVER_METERED_STORE_H_
#define POMCPE_SERVER_METERED_STORE_H_

#include <memory>
#include <string>

#include "server/metrics.h"
#include "store/session_store.h"

namespace pomcpe {

class MeteredStore final : public SessionStore {
 public:
  MeteredStore(std::shared_ptr<SessionStore> store, std::shared_ptr<ServerMetrics> metrics);

  const std::string& name() const override { return store_->name(); }
  absl::Status Insert(absl::string_view id, absl::string_view token_hash, absl::string_view spec,
                      absl::string_view state, absl::Time now) override;
  absl::StatusOr<StoredSession> Load(absl::string_view id) override;
  absl::StatusOr<StoredSession> LoadState(absl::string_view id) override;
  absl::StatusOr<int64_t> Version(absl::string_view id) override;
  absl::Status CompareAndSwap(absl::string_view id, absl::string_view token_hash,
                              int64_t expected_version, absl::string_view state,
                              absl::Time now) override;
  absl::Status Touch(absl::string_view id, absl::string_view token_hash, absl::Time now) override;
  absl::Status Delete(absl::string_view id) override;
  absl::StatusOr<std::string> SessionForToken(absl::string_view token_hash) override;
  absl::StatusOr<int64_t> DeleteIdle(absl::Time cutoff) override;
  absl::StatusOr<Usage> Measure() override;

 private:
  // Runs `call` (returning a Status or StatusOr) and records it as `operation`.
  template <typename Call>
  auto Timed(const char* operation, Call call);

  const std::shared_ptr<SessionStore> store_;
  const std::shared_ptr<ServerMetrics> metrics_;
};

}  // namespace pomcpe

#endif  // POMCPE_SERVER_METERED_STORE_H_
