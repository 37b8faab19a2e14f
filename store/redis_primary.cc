// Copyright 2026 The pomcpe Authors.

#include "store/redis_primary.h"

#include <hiredis/hiredis.h>

#include <memory>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "port/quote.h"
#include "port/status_reason.h"

namespace pomcpe {

std::string RedisAddress::ToString() const { return absl::StrCat(host, ":", port); }

absl::StatusOr<RedisAddress> ParseRedisAddress(absl::string_view text) {
  const size_t colon = text.rfind(':');
  int port = 0;
  if (colon == absl::string_view::npos || colon == 0 ||
      !absl::SimpleAtoi(text.substr(colon + 1), &port) || port < 1 || port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat("a Redis address is HOST:PORT, got ", Quote(text)));
  }
  return RedisAddress{std::string(text.substr(0, colon)), port};
}

RedisPrimary::RedisPrimary(RedisAddress fixed)
    : timeout_(absl::ZeroDuration()), known_(true), primary_(std::move(fixed)), generation_(1) {}

RedisPrimary::RedisPrimary(std::vector<RedisAddress> sentinels, std::string master_name,
                           absl::Duration timeout)
    : sentinels_(std::move(sentinels)), master_name_(std::move(master_name)), timeout_(timeout) {}

absl::StatusOr<RedisPrimary::Current> RedisPrimary::Get() {
  {
    MutexLock lock(&mu_);
    if (known_) return Current{primary_, generation_};
  }
  // Asked without the lock: a sentinel that does not answer takes a
  // timeout, and other calls need not queue behind it. The one that
  // answered last is asked first: a dead one would cost every call its
  // timeout (or a name lookup that stalls) before the next is asked.
  size_t first;
  {
    MutexLock lock(&mu_);
    first = last_answered_;
  }
  std::string why;
  for (size_t i = 0; i < sentinels_.size(); ++i) {
    const size_t at = (first + i) % sentinels_.size();
    absl::StatusOr<RedisAddress> named = Ask(sentinels_[at]);
    if (!named.ok()) {
      absl::StrAppend(&why, why.empty() ? "" : "; ", named.status().message());
      continue;
    }
    MutexLock lock(&mu_);
    last_answered_ = at;
    if (!known_ || !(primary_ == *named)) {
      primary_ = *std::move(named);
      ++generation_;
    }
    known_ = true;
    return Current{primary_, generation_};
  }
  return SessionStoreError(
      absl::StatusCode::kUnavailable,
      absl::StrCat("the server's session store has no primary that a sentinel names (", why, ")"));
}

void RedisPrimary::Forget(uint64_t generation) {
  if (!from_sentinel()) return;
  MutexLock lock(&mu_);
  if (generation == generation_) known_ = false;
}

absl::StatusOr<RedisAddress> RedisPrimary::Ask(const RedisAddress& sentinel) const {
  const int64_t us = absl::ToInt64Microseconds(timeout_);
  const timeval timeout{static_cast<time_t>(us / 1000000), static_cast<suseconds_t>(us % 1000000)};
  std::unique_ptr<redisContext, void (*)(redisContext*)> c(
      redisConnectWithTimeout(sentinel.host.c_str(), sentinel.port, timeout), redisFree);
  const std::string who = absl::StrCat("sentinel ", sentinel.ToString());
  if (c == nullptr || c->err != 0) {
    return absl::UnavailableError(
        absl::StrCat(who, ": ", c != nullptr ? c->errstr : "out of memory"));
  }
  redisSetTimeout(c.get(), timeout);
  std::unique_ptr<redisReply, void (*)(void*)> r(
      static_cast<redisReply*>(redisCommand(c.get(), "SENTINEL get-master-addr-by-name %s",
                                            master_name_.c_str())),
      freeReplyObject);
  if (r == nullptr) return absl::UnavailableError(absl::StrCat(who, ": ", c->errstr));
  if (r->type == REDIS_REPLY_NIL) {
    return absl::UnavailableError(absl::StrCat(who, " monitors no master ", Quote(master_name_)));
  }
  if (r->type != REDIS_REPLY_ARRAY || r->elements != 2 ||
      r->element[0]->type != REDIS_REPLY_STRING || r->element[1]->type != REDIS_REPLY_STRING) {
    return absl::UnavailableError(absl::StrCat(who, ": unexpected reply"));
  }
  return ParseRedisAddress(absl::StrCat(absl::string_view(r->element[0]->str, r->element[0]->len),
                                        ":",
                                        absl::string_view(r->element[1]->str, r->element[1]->len)));
}

}  // namespace pomcpe
