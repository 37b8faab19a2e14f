// Copyright 2026 The pomcpe Authors.

#include "store/redis_store.h"

#include <hiredis/hiredis.h>

#include <cerrno>
#include <cstring>

#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/strings/numbers.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "port/mutex.h"
#include "port/quote.h"
#include "port/status_reason.h"
#include "store/redis_primary.h"

namespace pomcpe {
namespace {

// KEYS: session, token index. ARGV: id, token_hash, spec, state, now_us, ttl_ms.
constexpr char kInsert[] = R"lua(
if redis.call('EXISTS', KEYS[1]) == 1 then return 0 end
redis.call('HSET', KEYS[1], 'version', 0, 'last_write', ARGV[5], 'spec', ARGV[3],
           'state', ARGV[4], 'token_hash', ARGV[2])
redis.call('SET', KEYS[2], ARGV[1])
if tonumber(ARGV[6]) > 0 then
  redis.call('PEXPIRE', KEYS[1], ARGV[6])
  redis.call('PEXPIRE', KEYS[2], ARGV[6])
end
return 1
)lua";

// KEYS: session, token index. ARGV: expected version, state, now_us, ttl_ms.
// -1: no such session; -2 - v: the version is v, not the expected; 1: done.
constexpr char kSwap[] = R"lua(
local v = redis.call('HGET', KEYS[1], 'version')
if not v then return -1 end
if v ~= ARGV[1] then return -2 - tonumber(v) end
redis.call('HSET', KEYS[1], 'version', tonumber(v) + 1, 'state', ARGV[2], 'last_write', ARGV[3])
if tonumber(ARGV[4]) > 0 then
  redis.call('PEXPIRE', KEYS[1], ARGV[4])
  redis.call('PEXPIRE', KEYS[2], ARGV[4])
end
return 1
)lua";

// KEYS: session, token index. ARGV: now_us, ttl_ms. 0: no such session.
constexpr char kTouch[] = R"lua(
if redis.call('EXISTS', KEYS[1]) == 0 then return 0 end
redis.call('HSET', KEYS[1], 'last_write', ARGV[1])
if tonumber(ARGV[2]) > 0 then
  redis.call('PEXPIRE', KEYS[1], ARGV[2])
  redis.call('PEXPIRE', KEYS[2], ARGV[2])
end
return 1
)lua";

// KEYS: session. 0: no such session.
constexpr char kDelete[] = R"lua(
local h = redis.call('HGET', KEYS[1], 'token_hash')
if not h then return 0 end
redis.call('DEL', KEYS[1], ARGV[1] .. h)
return 1
)lua";

constexpr char kSessionPrefix[] = "pomcpe:session:";
constexpr char kTokenPrefix[] = "pomcpe:token:";

struct ReplyDeleter {
  void operator()(redisReply* r) const { freeReplyObject(r); }
};
using Reply = std::unique_ptr<redisReply, ReplyDeleter>;
struct ContextDeleter {
  void operator()(redisContext* c) const { redisFree(c); }
};
using Connection = std::unique_ptr<redisContext, ContextDeleter>;

std::string Hex(absl::string_view bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (unsigned char c : bytes) {
    out.push_back(kDigits[c >> 4]);
    out.push_back(kDigits[c & 15]);
  }
  return out;
}

// A pooled connection, and the primary it was made to.
struct Pooled {
  Connection connection;
  uint64_t generation = 0;
};

class RedisStore final : public SessionStore {
 public:
  // `replicas`: how many replicas must confirm each write (WAIT) before it
  // is acknowledged; 0: none.
  RedisStore(std::string name, std::unique_ptr<RedisPrimary> primary, int db, int replicas,
             SessionStoreOptions options)
      : name_(std::move(name)), primary_(std::move(primary)), db_(db), replicas_(replicas),
        options_(std::move(options)) {}

  const std::string& name() const override { return name_; }

  absl::Status Insert(absl::string_view id, absl::string_view token_hash, absl::string_view spec,
                      absl::string_view state, absl::Time now) override {
    const std::string now_us = absl::StrCat(absl::ToUnixMicros(now));
    absl::StatusOr<Reply> r = RunWrite({"EVAL", kInsert, "2", SessionKey(id), TokenKey(token_hash),
                                        id, Hex(token_hash), spec, state, now_us, Ttl()});
    if (!r.ok()) return r.status();
    if ((*r)->type != REDIS_REPLY_INTEGER) return Unexpected("insert");
    if ((*r)->integer == 0) {
      return SessionStoreError(absl::StatusCode::kAlreadyExists, absl::StrCat("the server's session store holds ", Quote(id)));
    }
    return absl::OkStatus();
  }

  absl::StatusOr<StoredSession> Load(absl::string_view id) override {
    return Fetch(id, /*with_spec=*/true);
  }
  absl::StatusOr<StoredSession> LoadState(absl::string_view id) override {
    return Fetch(id, /*with_spec=*/false);
  }

  absl::StatusOr<int64_t> Version(absl::string_view id) override {
    absl::StatusOr<Reply> r = Run({"HGET", SessionKey(id), "version"});
    if (!r.ok()) return r.status();
    if ((*r)->type == REDIS_REPLY_NIL) return Missing(id);
    int64_t version;
    if ((*r)->type != REDIS_REPLY_STRING ||
        !absl::SimpleAtoi(absl::string_view((*r)->str, (*r)->len), &version)) {
      return Unexpected("version");
    }
    return version;
  }

  absl::Status CompareAndSwap(absl::string_view id, absl::string_view token_hash,
                              int64_t expected_version, absl::string_view state,
                              absl::Time now) override {
    absl::StatusOr<Reply> r = RunWrite(
        {"EVAL", kSwap, "2", SessionKey(id), TokenKey(token_hash),
         absl::StrCat(expected_version), state, absl::StrCat(absl::ToUnixMicros(now)), Ttl()});
    if (!r.ok()) return r.status();
    if ((*r)->type != REDIS_REPLY_INTEGER) return Unexpected("write");
    const long long result = (*r)->integer;
    if (result == 1) return absl::OkStatus();
    if (result == -1) return Missing(id);
    return SessionStoreError(absl::StatusCode::kAborted, absl::StrCat("session ", Quote(id), " is at version ", -2 - result,
                                           " in the server's session store, not ", expected_version));
  }

  absl::Status Touch(absl::string_view id, absl::string_view token_hash,
                     absl::Time now) override {
    absl::StatusOr<Reply> r = Run({"EVAL", kTouch, "2", SessionKey(id), TokenKey(token_hash),
                                   absl::StrCat(absl::ToUnixMicros(now)), Ttl()});
    if (!r.ok()) return r.status();
    if ((*r)->type != REDIS_REPLY_INTEGER) return Unexpected("touch");
    return (*r)->integer == 1 ? absl::OkStatus() : Missing(id);
  }

  absl::Status Delete(absl::string_view id) override {
    absl::StatusOr<Reply> r = RunWrite({"EVAL", kDelete, "1", SessionKey(id), kTokenPrefix});
    if (!r.ok()) return r.status();
    if ((*r)->type != REDIS_REPLY_INTEGER) return Unexpected("delete");
    return (*r)->integer == 1 ? absl::OkStatus() : Missing(id);
  }

  absl::StatusOr<std::string> SessionForToken(absl::string_view token_hash) override {
    absl::StatusOr<Reply> r = Run({"GET", TokenKey(token_hash)});
    if (!r.ok()) return r.status();
    if ((*r)->type == REDIS_REPLY_NIL) return absl::NotFoundError("no session has this token");
    if ((*r)->type != REDIS_REPLY_STRING) return Unexpected("read");
    return std::string((*r)->str, (*r)->len);
  }

  absl::StatusOr<int64_t> DeleteIdle(absl::Time) override { return 0; }  // keys expire

  absl::StatusOr<Usage> Measure() override {
    // Counts by SCAN (never KEYS, which blocks Redis), and sizes by MEMORY
    // USAGE: what the records take in Redis's memory, overheads included.
    Usage usage;
    std::string cursor = "0";
    do {
      absl::StatusOr<Reply> r =
          Run({"SCAN", cursor, "MATCH", absl::StrCat(kSessionPrefix, "*"), "COUNT", "1000"});
      if (!r.ok()) return r.status();
      if ((*r)->type != REDIS_REPLY_ARRAY || (*r)->elements != 2) return Unexpected("scan");
      cursor.assign((*r)->element[0]->str, (*r)->element[0]->len);
      const redisReply* keys = (*r)->element[1];
      for (size_t i = 0; i < keys->elements; ++i) {
        const std::string key(keys->element[i]->str, keys->element[i]->len);
        absl::StatusOr<Reply> m = Run({"MEMORY", "USAGE", key, "SAMPLES", "0"});
        if (!m.ok()) return m.status();
        if ((*m)->type != REDIS_REPLY_INTEGER) continue;  // expired meanwhile
        ++usage.records;
        usage.bytes += (*m)->integer;
      }
    } while (cursor != "0");
    return usage;
  }

 private:
  std::string SessionKey(absl::string_view id) const { return absl::StrCat(kSessionPrefix, id); }
  std::string TokenKey(absl::string_view hash) const { return absl::StrCat(kTokenPrefix, Hex(hash)); }
  std::string Ttl() const {
    return absl::StrCat(std::max<int64_t>(0, absl::ToInt64Milliseconds(options_.idle_timeout)));
  }

  absl::StatusOr<StoredSession> Fetch(absl::string_view id, bool with_spec) {
    std::vector<std::string> command = {"HMGET", SessionKey(id), "version", "last_write", "state"};
    if (with_spec) command.push_back("spec");
    std::vector<absl::string_view> args(command.begin(), command.end());
    absl::StatusOr<Reply> r = Run(args);
    if (!r.ok()) return r.status();
    const redisReply* reply = r->get();
    if (reply->type != REDIS_REPLY_ARRAY || reply->elements != command.size() - 2) {
      return Unexpected("load");
    }
    if (reply->element[0]->type == REDIS_REPLY_NIL) return Missing(id);
    for (size_t i = 0; i < reply->elements; ++i) {
      // A record with a field missing is one that a partial write (none of
      // ours does that) or a hand left behind: the caller sees a corrupt
      // record, not an empty one.
      if (reply->element[i]->type != REDIS_REPLY_STRING) {
        return SessionStoreError(absl::StatusCode::kDataLoss,
                                 absl::StrCat("session ", Quote(id),
                                              " in the server's session store lacks field ",
                                              command[i + 2]));
      }
    }
    auto text = [&](size_t i) {
      return std::string(reply->element[i]->str, reply->element[i]->len);
    };
    StoredSession out;
    int64_t last_write_us = 0;
    if (!absl::SimpleAtoi(text(0), &out.version) || !absl::SimpleAtoi(text(1), &last_write_us)) {
      return SessionStoreError(absl::StatusCode::kDataLoss,
          absl::StrCat("session ", Quote(id), " in the server's session store has a malformed version or time"));
    }
    out.last_write = absl::FromUnixMicros(last_write_us);
    out.state = text(2);
    if (with_spec) out.spec = text(3);
    return out;
  }

  // Runs one command on a pooled connection (a new one if none is idle).
  // A connection that fails is dropped, so the next call connects anew;
  // with Sentinel the primary is asked for again too.
  absl::StatusOr<Reply> Run(std::initializer_list<absl::string_view> args) {
    return Run(std::vector<absl::string_view>(args), /*confirm=*/false);
  }
  // Run with a WAIT for replicas_ replicas to hold the write, in the same
  // round trip: what a failover promotes then has it.
  absl::StatusOr<Reply> RunWrite(std::initializer_list<absl::string_view> args) {
    return Run(std::vector<absl::string_view>(args), /*confirm=*/replicas_ > 0);
  }
  absl::StatusOr<Reply> Run(const std::vector<absl::string_view>& args, bool confirm = false) {
    absl::StatusOr<Pooled> c = Take();
    if (!c.ok()) return c.status();
    Reply reply, waited;
    if (confirm) {
      // The write and its WAIT go in one round trip. WAIT answers after up
      // to replica_timeout: the connection's read timeout must not cut it
      // short.
      const std::string count = absl::StrCat(replicas_);
      const std::string wait_ms =
          absl::StrCat(std::max<int64_t>(1, absl::ToInt64Milliseconds(options_.replica_timeout)));
      redisSetTimeout(c->connection.get(),
                      ToTimeval(options_.timeout + options_.replica_timeout));
      Append(*c, args);
      Append(*c, {"WAIT", count, wait_ms});
      reply = NextReply(*c);
      if (reply != nullptr) waited = NextReply(*c);
      if (reply == nullptr || waited == nullptr) return Broken(*c);
      redisSetTimeout(c->connection.get(), ToTimeval(options_.timeout));
    } else {
      reply = Command(*c, args);
      if (reply == nullptr) return Broken(*c);  // the connection is dropped with c
    }
    if (reply->type == REDIS_REPLY_ERROR) {
      const std::string error(reply->str, reply->len);
      // A primary that a failover demoted answers writes READONLY: the
      // sentinels know the new one.
      if (absl::StartsWith(error, "READONLY")) {
        primary_->Forget(c->generation);
        return SessionStoreError(
            absl::StatusCode::kUnavailable,
            absl::StrCat("the server's session store's primary is a replica now (a failover): ",
                         error));
      }
      Give(*std::move(c));
      // Redis at its maxmemory refuses writes until memory is freed: as a
      // full disk, RESOURCE_EXHAUSTED, which clients do not retry.
      if (absl::StartsWith(error, "OOM")) {
        return SessionStoreError(absl::StatusCode::kResourceExhausted,
                                 absl::StrCat("the server's session store is out of space: ", error));
      }
      return SessionStoreError(absl::StatusCode::kUnavailable, absl::StrCat("the server's session store: ", error));
    }
    if (confirm) {
      if (waited->type != REDIS_REPLY_INTEGER) return Unexpected("WAIT");
      if (waited->integer < replicas_) {
        // The primary has the write, but a failover now could lose it: the
        // caller must not count on it (its memory does not run ahead).
        Give(*std::move(c));
        return SessionStoreError(
            absl::StatusCode::kUnavailable,
            absl::StrCat("the server's session store: ", waited->integer, " of ", replicas_,
                         " replicas confirmed the write within ",
                         absl::FormatDuration(options_.replica_timeout),
                         " (--session_store_replicas)"));
      }
    }
    Give(*std::move(c));
    return reply;
  }

  // Queues a command on c's output buffer; NextReply sends what is queued
  // and reads one reply (null when the connection failed).
  void Append(Pooled& c, const std::vector<absl::string_view>& args) {
    std::vector<const char*> argv;
    std::vector<size_t> lengths;
    for (absl::string_view a : args) {
      argv.push_back(a.data());
      lengths.push_back(a.size());
    }
    redisAppendCommandArgv(c.connection.get(), static_cast<int>(argv.size()), argv.data(),
                           lengths.data());
  }
  Reply NextReply(Pooled& c) {
    void* reply = nullptr;
    if (redisGetReply(c.connection.get(), &reply) != REDIS_OK) return nullptr;
    return Reply(static_cast<redisReply*>(reply));
  }

  Reply Command(Pooled& c, const std::vector<absl::string_view>& args) {
    Append(c, args);
    return NextReply(c);
  }


  absl::StatusOr<Pooled> Take() {
    absl::StatusOr<RedisPrimary::Current> primary = primary_->Get();
    if (!primary.ok()) return primary.status();
    {
      MutexLock lock(&mu_);
      // Connections to a primary that is no longer the one are dropped.
      while (!idle_.empty()) {
        Pooled c = std::move(idle_.back());
        idle_.pop_back();
        if (c.generation == primary->generation) return c;
      }
    }
    const timeval timeout = ToTimeval(options_.timeout);
    Pooled c{Connection(redisConnectWithTimeout(primary->address.host.c_str(),
                                                primary->address.port, timeout)),
             primary->generation};
    if (c.connection == nullptr) {
      return SessionStoreError(absl::StatusCode::kUnavailable, absl::StrCat("the server's session store: out of memory"));
    }
    if (c.connection->err != 0) return Broken(c);
    redisSetTimeout(c.connection.get(), timeout);
    if (!options_.password.empty()) {
      Reply r = Command(c, {"AUTH", options_.password});
      if (r == nullptr) return Broken(c);
      if (r->type == REDIS_REPLY_ERROR) {
        return SessionStoreError(
            absl::StatusCode::kUnavailable,
            absl::StrCat("the server's session store: authentication failed: ", r->str));
      }
    }
    if (primary_->from_sentinel()) {
      // A sentinel's answer can be a beat behind a failover: take only a
      // server that says it is the primary.
      Reply r = Command(c, {"ROLE"});
      if (r == nullptr) return Broken(c);
      if (r->type != REDIS_REPLY_ARRAY || r->elements == 0 ||
          r->element[0]->type != REDIS_REPLY_STRING ||
          absl::string_view(r->element[0]->str, r->element[0]->len) != "master") {
        primary_->Forget(c.generation);
        return SessionStoreError(
            absl::StatusCode::kUnavailable,
            absl::StrCat("the server's session store has no primary now: the sentinels name ",
                         primary->address.ToString(), ", a replica (a failover is under way)"));
      }
    }
    if (db_ != 0) {
      const std::string db = absl::StrCat(db_);
      Reply r = Command(c, {"SELECT", db});
      if (r == nullptr) return Broken(c);
      if (r->type == REDIS_REPLY_ERROR) {
        return SessionStoreError(absl::StatusCode::kUnavailable, absl::StrCat("the server's session store: ", r->str));
      }
    }
    return c;
  }

  void Give(Pooled c) {
    MutexLock lock(&mu_);
    // More idle connections than this are not worth keeping: each is a
    // client on the Redis server.
    if (idle_.size() < 16) idle_.push_back(std::move(c));
  }

  // A connection that failed: with Sentinel, its primary may be gone.
  absl::Status Broken(const Pooled& c) {
    primary_->Forget(c.generation);
    return Broken(*c.connection);
  }
  absl::Status Broken(const redisContext& c) const {
    // hiredis reports a read that timed out as the errno it saw (EAGAIN on
    // a blocking socket with a timeout): say what that means.
    const bool timed_out = c.err == REDIS_ERR_IO && std::strcmp(c.errstr, std::strerror(EAGAIN)) == 0;
    return SessionStoreError(
        absl::StatusCode::kUnavailable,
        absl::StrCat("the server's session store: ",
                     timed_out ? absl::StrCat("no answer within ", absl::FormatDuration(options_.timeout))
                     : c.err != 0 ? std::string(c.errstr) : std::string("connection lost")));
  }
  absl::Status Unexpected(absl::string_view what) const {
    return SessionStoreError(absl::StatusCode::kUnavailable,
        absl::StrCat("the server's session store: unexpected reply to ", what));
  }
  absl::Status Missing(absl::string_view id) const {
    return absl::NotFoundError(absl::StrCat("no session ", Quote(id)));
  }
  static timeval ToTimeval(absl::Duration d) {
    const int64_t us = absl::ToInt64Microseconds(d);
    return timeval{static_cast<time_t>(us / 1000000), static_cast<suseconds_t>(us % 1000000)};
  }

  const std::string name_;
  const std::unique_ptr<RedisPrimary> primary_;
  const int db_;
  const int replicas_;
  const SessionStoreOptions options_;
  Mutex mu_;
  std::vector<Pooled> idle_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

absl::StatusOr<std::unique_ptr<SessionStore>> OpenRedisStore(const std::string& url,
                                                             const SessionStoreOptions& options) {
  constexpr absl::string_view kScheme = "redis://";
  constexpr absl::string_view kSentinelScheme = "redis-sentinel://";
  const bool sentinel = absl::StartsWith(url, kSentinelScheme);
  const auto invalid = [&] {
    return absl::InvalidArgumentError(absl::StrCat(
        "--session_store: a Redis store is redis://HOST:PORT[/DB] or "
        "redis-sentinel://HOST:PORT[,HOST:PORT...]/MASTER_NAME[/DB], got ",
        Quote(url)));
  };
  if (!sentinel && !absl::StartsWith(url, kScheme)) return invalid();
  const std::vector<absl::string_view> parts = absl::StrSplit(
      absl::string_view(url).substr(sentinel ? kSentinelScheme.size() : kScheme.size()), '/');
  // redis: ADDRESS[/DB]; redis-sentinel: ADDRESSES/NAME[/DB].
  const size_t fixed_parts = sentinel ? 2 : 1;
  if (parts.size() < fixed_parts || parts.size() > fixed_parts + 1) return invalid();
  int db = 0;
  if (parts.size() == fixed_parts + 1 && (!absl::SimpleAtoi(parts.back(), &db) || db < 0)) {
    return invalid();
  }
  std::vector<RedisAddress> addresses;
  for (absl::string_view a : absl::StrSplit(parts[0], ',')) {
    absl::StatusOr<RedisAddress> address = ParseRedisAddress(a);
    if (!address.ok()) return invalid();
    addresses.push_back(*std::move(address));
  }
  if (addresses.empty() || (!sentinel && addresses.size() != 1)) return invalid();
  if (sentinel && parts[1].empty()) return invalid();
  const int replicas = options.replicas >= 0 ? options.replicas : (sentinel ? 1 : 0);
  std::unique_ptr<RedisPrimary> primary =
      sentinel ? std::make_unique<RedisPrimary>(std::move(addresses), std::string(parts[1]),
                                                options.timeout)
               : std::make_unique<RedisPrimary>(std::move(addresses[0]));
  return std::make_unique<RedisStore>(url, std::move(primary), db, replicas, options);
}

}  // namespace pomcpe
