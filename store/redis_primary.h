// Copyright 2026 The pomcpe Authors.
//
// Where a Redis session store's primary is. For redis://HOST:PORT it is
// that address, always. For redis-sentinel://HOST:PORT[,HOST:PORT...]/NAME
// it is what Redis Sentinel says (SENTINEL get-master-addr-by-name NAME,
// asked of each sentinel in turn until one answers), kept until the store
// finds it wrong (it stopped answering, or it answered READONLY: a failover
// demoted it) and asks again. Sentinel promotes a replica some seconds
// after the primary dies (down-after-milliseconds, then the election);
// until then the sentinels name the dead one, and calls fail UNAVAILABLE.
//
// Thread-safe.

#ifndef POMCPE_STORE_REDIS_PRIMARY_H_
#define POMCPE_STORE_REDIS_PRIMARY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "port/mutex.h"

namespace pomcpe {

struct RedisAddress {
  std::string host;
  int port = 0;

  std::string ToString() const;
  bool operator==(const RedisAddress& other) const = default;
};

// HOST:PORT, the port in [1, 65535]; INVALID_ARGUMENT otherwise.
absl::StatusOr<RedisAddress> ParseRedisAddress(absl::string_view text);

class RedisPrimary {
 public:
  // The fixed primary of redis://.
  explicit RedisPrimary(RedisAddress fixed);
  // The primary the sentinels name for `master_name`; each is asked with
  // `timeout` to connect and to answer.
  RedisPrimary(std::vector<RedisAddress> sentinels, std::string master_name,
               absl::Duration timeout);

  RedisPrimary(const RedisPrimary&) = delete;
  RedisPrimary& operator=(const RedisPrimary&) = delete;

  // The primary now, with the generation of that answer (it changes each
  // time a new answer is taken, so that connections made to an older
  // primary can be told apart). UNAVAILABLE naming the store's role when no
  // sentinel answers.
  struct Current {
    RedisAddress address;
    uint64_t generation = 0;
  };
  absl::StatusOr<Current> Get();
  // The primary of `generation` was found wrong: the next Get asks the
  // sentinels again. A no-op for a fixed primary, or for an older
  // generation than the one held.
  void Forget(uint64_t generation);

  bool from_sentinel() const { return !sentinels_.empty(); }

 private:
  absl::StatusOr<RedisAddress> Ask(const RedisAddress& sentinel) const;

  const std::vector<RedisAddress> sentinels_;
  const std::string master_name_;
  const absl::Duration timeout_;
  Mutex mu_;
  bool known_ ABSL_GUARDED_BY(mu_) = false;
  RedisAddress primary_ ABSL_GUARDED_BY(mu_);
  uint64_t generation_ ABSL_GUARDED_BY(mu_) = 0;
  size_t last_answered_ ABSL_GUARDED_BY(mu_) = 0;  // index in sentinels_
};

}  // namespace pomcpe

#endif  // POMCPE_STORE_REDIS_PRIMARY_H_
