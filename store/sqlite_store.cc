// Copyright 2026 The pomcpe Authors.

#include "store/sqlite_store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "port/mutex.h"
#include "port/quote.h"
#include "port/status_reason.h"

namespace pomcpe {
namespace {

constexpr char kSchema[] = R"sql(
CREATE TABLE IF NOT EXISTS pomcpe_sessions (
  id TEXT PRIMARY KEY,
  token_hash BLOB NOT NULL,
  version INTEGER NOT NULL,
  last_write_us INTEGER NOT NULL,
  spec BLOB NOT NULL,
  state BLOB NOT NULL);
CREATE INDEX IF NOT EXISTS pomcpe_sessions_by_token ON pomcpe_sessions (token_hash);
CREATE INDEX IF NOT EXISTS pomcpe_sessions_by_last_write ON pomcpe_sessions (last_write_us);
)sql";

// The statements, prepared once; the ? are bound in this order.
enum Statement {
  kInsert,      // id, token_hash, last_write_us, spec, state
  kLoad,        // id -> version, last_write_us, state, spec
  kLoadState,   // id -> version, last_write_us, state
  kVersion,     // id -> version
  kSwap,        // state, last_write_us, id, expected version
  kTouch,       // last_write_us, id
  kDelete,      // id
  kForToken,    // token_hash -> id
  kDeleteIdle,  // cutoff_us
  kMeasure,     // -> records, bytes
  kStatements,
};
constexpr const char* kSql[kStatements] = {
    "INSERT INTO pomcpe_sessions (id, token_hash, version, last_write_us, spec, state) "
    "VALUES (?, ?, 0, ?, ?, ?)",
    "SELECT version, last_write_us, state, spec FROM pomcpe_sessions WHERE id = ?",
    "SELECT version, last_write_us, state FROM pomcpe_sessions WHERE id = ?",
    "SELECT version FROM pomcpe_sessions WHERE id = ?",
    "UPDATE pomcpe_sessions SET state = ?, last_write_us = ?, version = version + 1 "
    "WHERE id = ? AND version = ?",
    "UPDATE pomcpe_sessions SET last_write_us = ? WHERE id = ?",
    "DELETE FROM pomcpe_sessions WHERE id = ?",
    "SELECT id FROM pomcpe_sessions WHERE token_hash = ? LIMIT 1",
    "DELETE FROM pomcpe_sessions WHERE last_write_us < ?",
    "SELECT count(*), coalesce(sum(length(id) + length(token_hash) + length(spec) + "
    "length(state) + 16), 0) FROM pomcpe_sessions",
};

std::string Blob(sqlite3_stmt* statement, int column) {
  const void* data = sqlite3_column_blob(statement, column);
  const int size = sqlite3_column_bytes(statement, column);
  return data == nullptr ? std::string() : std::string(static_cast<const char*>(data), size);
}

class SqliteStore final : public SessionStore {
 public:
  SqliteStore(std::string name, sqlite3* db) : name_(std::move(name)), db_(db) {}
  ~SqliteStore() override {
    for (sqlite3_stmt* s : statements_) sqlite3_finalize(s);
    sqlite3_close(db_);
  }

  absl::Status Prepare() {
    char* error = nullptr;
    if (sqlite3_exec(db_, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", nullptr,
                     nullptr, &error) != SQLITE_OK ||
        sqlite3_exec(db_, kSchema, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = error != nullptr ? error : sqlite3_errmsg(db_);
      sqlite3_free(error);
      return absl::UnavailableError(absl::StrCat("session store ", name_, ": ", message));
    }
    for (int i = 0; i < kStatements; ++i) {
      if (sqlite3_prepare_v2(db_, kSql[i], -1, &statements_[i], nullptr) != SQLITE_OK) {
        return absl::UnavailableError(
            absl::StrCat("session store ", name_, ": prepare failed: ", sqlite3_errmsg(db_)));
      }
    }
    return absl::OkStatus();
  }

  const std::string& name() const override { return name_; }

  absl::Status Insert(absl::string_view id, absl::string_view token_hash, absl::string_view spec,
                      absl::string_view state, absl::Time now) override {
    MutexLock lock(&mu_);
    Query s = Bind(kInsert, {Text(id), BlobArg(token_hash), Int(now), BlobArg(spec),
                                     BlobArg(state)});
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_CONSTRAINT) {
      return SessionStoreError(absl::StatusCode::kAlreadyExists, absl::StrCat("the server's session store holds ", Quote(id)));
    }
    if (rc != SQLITE_DONE) return Failure("insert");
    return absl::OkStatus();
  }

  absl::StatusOr<StoredSession> Load(absl::string_view id) override {
    return Fetch(id, /*with_spec=*/true);
  }
  absl::StatusOr<StoredSession> LoadState(absl::string_view id) override {
    return Fetch(id, /*with_spec=*/false);
  }

  absl::StatusOr<int64_t> Version(absl::string_view id) override {
    MutexLock lock(&mu_);
    Query s = Bind(kVersion, {Text(id)});
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return Missing(id);
    if (rc != SQLITE_ROW) return Failure("read");
    return sqlite3_column_int64(s, 0);
  }

  absl::Status CompareAndSwap(absl::string_view id, absl::string_view, int64_t expected_version,
                              absl::string_view state, absl::Time now) override {
    MutexLock lock(&mu_);
    Query s = Bind(kSwap, {BlobArg(state), Int(now), Text(id), Int(expected_version)});
    if (sqlite3_step(s) != SQLITE_DONE) return Failure("write");
    if (sqlite3_changes(db_) == 1) return absl::OkStatus();
    // Nothing changed: either another writer moved the version on, or the
    // record is gone.
    Query v = Bind(kVersion, {Text(id)});
    const int rc = sqlite3_step(v);
    if (rc == SQLITE_DONE) return Missing(id);
    if (rc != SQLITE_ROW) return Failure("read");
    return SessionStoreError(
        absl::StatusCode::kAborted,
        absl::StrCat("session ", Quote(id), " is at version ", sqlite3_column_int64(v, 0),
                     " in the server's session store, not ", expected_version));
  }

  absl::Status Touch(absl::string_view id, absl::string_view, absl::Time now) override {
    MutexLock lock(&mu_);
    Query s = Bind(kTouch, {Int(now), Text(id)});
    if (sqlite3_step(s) != SQLITE_DONE) return Failure("write");
    if (sqlite3_changes(db_) == 0) return Missing(id);
    return absl::OkStatus();
  }

  absl::Status Delete(absl::string_view id) override {
    MutexLock lock(&mu_);
    Query s = Bind(kDelete, {Text(id)});
    if (sqlite3_step(s) != SQLITE_DONE) return Failure("delete");
    if (sqlite3_changes(db_) == 0) return Missing(id);
    return absl::OkStatus();
  }

  absl::StatusOr<std::string> SessionForToken(absl::string_view token_hash) override {
    MutexLock lock(&mu_);
    Query s = Bind(kForToken, {BlobArg(token_hash)});
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return absl::NotFoundError("no session has this token");
    if (rc != SQLITE_ROW) return Failure("read");
    return Blob(s, 0);
  }

  absl::StatusOr<int64_t> DeleteIdle(absl::Time cutoff) override {
    MutexLock lock(&mu_);
    Query s = Bind(kDeleteIdle, {Int(cutoff)});
    if (sqlite3_step(s) != SQLITE_DONE) return Failure("delete");
    return sqlite3_changes(db_);
  }

  absl::StatusOr<Usage> Measure() override {
    MutexLock lock(&mu_);
    Query s = Bind(kMeasure, {});
    if (sqlite3_step(s) != SQLITE_ROW) return Failure("read");
    return Usage{sqlite3_column_int64(s, 0), sqlite3_column_int64(s, 1)};
  }

 private:
  // One bound value: text, blob or integer.
  struct Arg {
    enum Kind { kText, kBlob, kInt } kind;
    absl::string_view bytes;
    int64_t number = 0;
  };
  static Arg Text(absl::string_view s) { return {Arg::kText, s, 0}; }
  static Arg BlobArg(absl::string_view s) { return {Arg::kBlob, s, 0}; }
  static Arg Int(int64_t n) { return {Arg::kInt, {}, n}; }
  static Arg Int(absl::Time t) { return Int(absl::ToUnixMicros(t)); }

  // A bound statement, reset when it goes out of scope: a SELECT left
  // stepped would hold its read transaction open, and in WAL mode that stops
  // checkpoints and lets the -wal file grow without end.
  class Query {
   public:
    explicit Query(sqlite3_stmt* s) : s_(s) {}
    Query(const Query&) = delete;
    Query& operator=(const Query&) = delete;
    ~Query() { sqlite3_reset(s_); }
    operator sqlite3_stmt*() const { return s_; }

   private:
    sqlite3_stmt* s_;
  };

  // The statement, bound; the values must outlive the Query.
  Query Bind(Statement which, std::initializer_list<Arg> args)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    sqlite3_stmt* s = statements_[which];
    sqlite3_clear_bindings(s);
    int i = 1;
    for (const Arg& a : args) {
      switch (a.kind) {
        case Arg::kText:
          sqlite3_bind_text(s, i, a.bytes.data(), static_cast<int>(a.bytes.size()),
                            SQLITE_STATIC);
          break;
        case Arg::kBlob:
          // A zero-length blob must still be a blob, not NULL (NOT NULL columns).
          sqlite3_bind_blob(s, i, a.bytes.empty() ? "" : a.bytes.data(),
                            static_cast<int>(a.bytes.size()), SQLITE_STATIC);
          break;
        case Arg::kInt:
          sqlite3_bind_int64(s, i, a.number);
          break;
      }
      ++i;
    }
    return Query(s);
  }

  // kLoad or kLoadState: version, last write, then the state (and the spec).
  absl::StatusOr<StoredSession> Fetch(absl::string_view id, bool with_spec) {
    MutexLock lock(&mu_);
    Query s = Bind(with_spec ? kLoad : kLoadState, {Text(id)});
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return Missing(id);
    if (rc != SQLITE_ROW) return Failure("load");
    StoredSession out;
    out.version = sqlite3_column_int64(s, 0);
    out.last_write = absl::FromUnixMicros(sqlite3_column_int64(s, 1));
    out.state = Blob(s, 2);
    if (with_spec) out.spec = Blob(s, 3);
    return out;
  }

  absl::Status Failure(absl::string_view what) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    // A full disk (or file system quota) is RESOURCE_EXHAUSTED, as gRPC
    // defines it: retrying does not help until someone frees space, so a
    // client must not retry it as it would UNAVAILABLE.
    if (sqlite3_errcode(db_) == SQLITE_FULL) {
      return SessionStoreError(absl::StatusCode::kResourceExhausted,
                               absl::StrCat("the server's session store is out of space: its ",
                                            what, " failed (", sqlite3_errmsg(db_), ")"));
    }
    return SessionStoreError(
        absl::StatusCode::kUnavailable,
        absl::StrCat("the server's session store failed to ", what, ": ", sqlite3_errmsg(db_)));
  }
  absl::Status Missing(absl::string_view id) const {
    return absl::NotFoundError(absl::StrCat("no session ", Quote(id)));
  }

  const std::string name_;
  Mutex mu_;
  sqlite3* const db_;  // one connection, used under mu_
  sqlite3_stmt* statements_[kStatements] ABSL_GUARDED_BY(mu_) = {};
};

}  // namespace

absl::StatusOr<std::unique_ptr<SessionStore>> OpenSqliteStore(const std::string& path,
                                                              const SessionStoreOptions& options) {
  const std::string name = absl::StrCat("sqlite:", path);
  // SQLite would create the file with the process's umask; sessions hold
  // their callers' beliefs and token hashes, so the file is the server's
  // alone (its -wal and -shm files take the same mode).
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (fd < 0) {
    return absl::UnavailableError(
        absl::StrCat("session store ", name, ": cannot open: ", std::strerror(errno)));
  }
  ::close(fd);
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    return absl::UnavailableError(absl::StrCat("session store ", name, ": ", message));
  }
  // Other processes on the same file (replicas on one host) hold its lock
  // for a write at a time; wait for them rather than fail at once.
  sqlite3_busy_timeout(db, static_cast<int>(absl::ToInt64Milliseconds(options.timeout)));
  auto store = std::make_unique<SqliteStore>(name, db);
  if (absl::Status s = store->Prepare(); !s.ok()) return s;
  return store;
}

}  // namespace pomcpe
