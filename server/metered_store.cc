// Copyright 2026 The pomcpe Authors.

#include "server/metered_store.h"

#include <utility>

#include "absl/time/clock.h"

namespace pomcpe {
namespace {

absl::StatusCode CodeOf(const absl::Status& status) { return status.code(); }
template <typename T>
absl::StatusCode CodeOf(const absl::StatusOr<T>& result) {
  return result.status().code();
}

}  // namespace

MeteredStore::MeteredStore(std::shared_ptr<SessionStore> store,
                           std::shared_ptr<ServerMetrics> metrics)
    : store_(std::move(store)), metrics_(std::move(metrics)) {}

template <typename Call>
auto MeteredStore::Timed(const char* operation, Call call) {
  const absl::Time began = absl::Now();
  auto result = call();
  metrics_->StoreOperation(operation, CodeOf(result), absl::ToDoubleSeconds(absl::Now() - began));
  return result;
}

absl::Status MeteredStore::Insert(absl::string_view id, absl::string_view token_hash,
                                  absl::string_view spec, absl::string_view state,
                                  absl::Time now) {
  return Timed("insert", [&] { return store_->Insert(id, token_hash, spec, state, now); });
}
absl::StatusOr<StoredSession> MeteredStore::Load(absl::string_view id) {
  return Timed("load", [&] { return store_->Load(id); });
}
absl::StatusOr<StoredSession> MeteredStore::LoadState(absl::string_view id) {
  return Timed("load_state", [&] { return store_->LoadState(id); });
}
absl::StatusOr<int64_t> MeteredStore::Version(absl::string_view id) {
  return Timed("version", [&] { return store_->Version(id); });
}
absl::Status MeteredStore::CompareAndSwap(absl::string_view id, absl::string_view token_hash,
                                          int64_t expected_version, absl::string_view state,
                                          absl::Time now) {
  return Timed("compare_and_swap", [&] {
    return store_->CompareAndSwap(id, token_hash, expected_version, state, now);
  });
}
absl::Status MeteredStore::Touch(absl::string_view id, absl::string_view token_hash,
                                 absl::Time now) {
  return Timed("touch", [&] { return store_->Touch(id, token_hash, now); });
}
absl::Status MeteredStore::Delete(absl::string_view id) {
  return Timed("delete", [&] { return store_->Delete(id); });
}
absl::StatusOr<std::string> MeteredStore::SessionForToken(absl::string_view token_hash) {
  return Timed("session_for_token", [&] { return store_->SessionForToken(token_hash); });
}
absl::StatusOr<int64_t> MeteredStore::DeleteIdle(absl::Time cutoff) {
  return Timed("delete_idle", [&] { return store_->DeleteIdle(cutoff); });
}
absl::StatusOr<SessionStore::Usage> MeteredStore::Measure() {
  return Timed("measure", [&] { return store_->Measure(); });
}

}  // namespace pomcpe
