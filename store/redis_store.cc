// Copyright 2026 The pomcpe Authors.

#include "store/redis_store.h"

#include <hiredis/hiredis.h>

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

class RedisStore final : public SessionStore {
 public:
  RedisStore(std::string name, std::string host, int port, int db, SessionStoreOptions options)
      : name_(std::move(name)), host_(std::move(host)), port_(port), db_(db),
        options_(std::move(options)) {}

  const std::string& name() const override { return name_; }

  absl::Status Insert(absl::string_view id, absl::string_view token_hash, absl::string_view spec,
                      absl::string_view state, absl::Time now) override {
    const std::string now_us = absl::StrCat(absl::ToUnixMicros(now));
    absl::StatusOr<Reply> r = Run({"EVAL", kInsert, "2", SessionKey(id), TokenKey(token_hash), id,
                                   Hex(token_hash), spec, state, now_us, Ttl()});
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
    absl::StatusOr<Reply> r =
        Run({"EVAL", kSwap, "2", SessionKey(id), TokenKey(token_hash),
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
    absl::StatusOr<Reply> r = Run({"EVAL", kDelete, "1", SessionKey(id), kTokenPrefix});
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
  // A connection that fails is dropped, so the next call connects anew.
  absl::StatusOr<Reply> Run(std::initializer_list<absl::string_view> args) {
    return Run(std::vector<absl::string_view>(args));
  }
  absl::StatusOr<Reply> Run(const std::vector<absl::string_view>& args) {
    absl::StatusOr<Connection> c = Take();
    if (!c.ok()) return c.status();
    std::vector<const char*> argv;
    std::vector<size_t> lengths;
    for (absl::string_view a : args) {
      argv.push_back(a.data());
      lengths.push_back(a.size());
    }
    Reply reply(static_cast<redisReply*>(redisCommandArgv(
        c->get(), static_cast<int>(argv.size()), argv.data(), lengths.data())));
    if (reply == nullptr) return Broken(**c);  // the connection is dropped with c
    if (reply->type == REDIS_REPLY_ERROR) {
      const std::string error(reply->str, reply->len);
      Give(*std::move(c));
      // Redis at its maxmemory refuses writes until memory is freed: as a
      // full disk, RESOURCE_EXHAUSTED, which clients do not retry.
      if (absl::StartsWith(error, "OOM")) {
        return SessionStoreError(absl::StatusCode::kResourceExhausted,
                                 absl::StrCat("the server's session store is out of space: ", error));
      }
      return SessionStoreError(absl::StatusCode::kUnavailable, absl::StrCat("the server's session store: ", error));
    }
    Give(*std::move(c));
    return reply;
  }

  absl::StatusOr<Connection> Take() {
    {
      MutexLock lock(&mu_);
      if (!idle_.empty()) {
        Connection c = std::move(idle_.back());
        idle_.pop_back();
        return c;
      }
    }
    const timeval timeout = ToTimeval(options_.timeout);
    Connection c(redisConnectWithTimeout(host_.c_str(), port_, timeout));
    if (c == nullptr) {
      return SessionStoreError(absl::StatusCode::kUnavailable, absl::StrCat("the server's session store: out of memory"));
    }
    if (c->err != 0) return Broken(*c);
    redisSetTimeout(c.get(), timeout);
    if (!options_.password.empty()) {
      const char* argv[] = {"AUTH", options_.password.data()};
      const size_t lengths[] = {4, options_.password.size()};
      Reply r(static_cast<redisReply*>(redisCommandArgv(c.get(), 2, argv, lengths)));
      if (r == nullptr) return Broken(*c);
      if (r->type == REDIS_REPLY_ERROR) {
        return SessionStoreError(
            absl::StatusCode::kUnavailable,
            absl::StrCat("the server's session store: authentication failed: ", r->str));
      }
    }
    if (db_ != 0) {
      Reply r(static_cast<redisReply*>(redisCommand(c.get(), "SELECT %d", db_)));
      if (r == nullptr) return Broken(*c);
      if (r->type == REDIS_REPLY_ERROR) {
        return SessionStoreError(absl::StatusCode::kUnavailable, absl::StrCat("the server's session store: ", r->str));
      }
    }
    return c;
  }

  void Give(Connection c) {
    MutexLock lock(&mu_);
    // More idle connections than this are not worth keeping: each is a
    // client on the Redis server.
    if (idle_.size() < 16) idle_.push_back(std::move(c));
  }

  absl::Status Broken(const redisContext& c) const {
    return SessionStoreError(absl::StatusCode::kUnavailable, absl::StrCat("the server's session store: ",
                                               c.err != 0 ? c.errstr : "connection lost"));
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
  const std::string host_;
  const int port_;
  const int db_;
  const SessionStoreOptions options_;
  Mutex mu_;
  std::vector<Connection> idle_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

absl::StatusOr<std::unique_ptr<SessionStore>> OpenRedisStore(const std::string& url,
                                                             const SessionStoreOptions& options) {
  constexpr absl::string_view kScheme = "redis://";
  const auto invalid = [&] {
    return absl::InvalidArgumentError(absl::StrCat(
        "--session_store: a Redis store is redis://HOST:PORT[/DB], got ", Quote(url)));
  };
  if (!absl::StartsWith(url, kScheme)) return invalid();
  absl::string_view rest = absl::string_view(url).substr(kScheme.size());
  int db = 0;
  if (const size_t slash = rest.find('/'); slash != absl::string_view::npos) {
    if (!absl::SimpleAtoi(rest.substr(slash + 1), &db) || db < 0) return invalid();
    rest = rest.substr(0, slash);
  }
  const size_t colon = rest.rfind(':');
  int port = 0;
  if (colon == absl::string_view::npos || colon == 0 ||
      !absl::SimpleAtoi(rest.substr(colon + 1), &port) || port < 1 || port > 65535) {
    return invalid();
  }
  std::string host(rest.substr(0, colon));
  return std::make_unique<RedisStore>(url, std::move(host), port, db, options);
}

}  // namespace pomcpe
