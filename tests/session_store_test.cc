// Copyright 2026 The pomcpe Authors.
//
// The SessionStore contract (store/session_store.h), the same cases on an
// SQLite file, on a real redis-server and on a Redis primary, replica and
// three sentinels started by the test: versions and compare-and-swap,
// deletes, the token index, idle expiry, a Redis that goes away and comes
// back, and a primary killed under Sentinel.

#include <sys/stat.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "gtest/gtest.h"
#include "port/status_reason.h"
#include "store/session_store.h"
#include "tests/local_process.h"
#include "tests/local_sentinel.h"

namespace pomcpe {
namespace {

class SessionStoreContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    SessionStoreOptions options;
    options.idle_timeout = absl::Minutes(10);
    if (GetParam() == "redis") {
      ASSERT_TRUE(redis_.Start()) << "redis-server did not start (scripts/setup installs it)";
      spec_ = redis_.url();
    } else if (GetParam() == "redis_sentinel") {
      std::string error;
      ASSERT_TRUE(sentinels_.Start(&error)) << error;
      spec_ = sentinels_.url();
    } else {
      spec_ = absl::StrCat("sqlite:", dir_.path(), "/sessions.db");
    }
    absl::StatusOr<std::unique_ptr<SessionStore>> store = OpenSessionStore(spec_, options);
    ASSERT_TRUE(store.ok()) << store.status();
    store_ = *std::move(store);
  }

  TempDir dir_;
  LocalRedis redis_;
  LocalSentinels sentinels_;
  std::string spec_;
  std::unique_ptr<SessionStore> store_;
};

TEST_P(SessionStoreContract, KeepsBothPartsAndVersionsEachStateWrite) {
  const absl::Time t0 = absl::FromUnixSeconds(1'800'000'000);
  // Binary parts with zero bytes must come back whole.
  const std::string spec("spec\0with zero", 14), state("state\0one", 9);
  ASSERT_TRUE(store_->Insert("s1", "hash1", spec, state, t0).ok());
  EXPECT_EQ(store_->Insert("s1", "hash1", spec, state, t0).code(),
            absl::StatusCode::kAlreadyExists);
  absl::StatusOr<StoredSession> loaded = store_->Load("s1");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->version, 0);
  EXPECT_EQ(loaded->spec, spec);
  EXPECT_EQ(loaded->state, state);
  EXPECT_EQ(loaded->last_write, t0);

  ASSERT_TRUE(store_->CompareAndSwap("s1", "hash1", 0, "state two", t0 + absl::Seconds(1)).ok());
  absl::Status stale = store_->CompareAndSwap("s1", "hash1", 0, "lost", t0);
  EXPECT_EQ(stale.code(), absl::StatusCode::kAborted) << stale;
  EXPECT_EQ(*store_->Version("s1"), 1);
  absl::StatusOr<StoredSession> state_only = store_->LoadState("s1");
  ASSERT_TRUE(state_only.ok());
  EXPECT_EQ(state_only->version, 1);
  EXPECT_EQ(state_only->state, "state two");
  EXPECT_TRUE(state_only->spec.empty());
  EXPECT_EQ(store_->Load("s1")->spec, spec);  // the spec is never rewritten
}

TEST_P(SessionStoreContract, UnknownAndDeletedIdsAreNotFoundEverywhere) {
  const absl::Time now = absl::Now();
  EXPECT_EQ(store_->Load("nobody").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->Version("nobody").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->CompareAndSwap("nobody", "h", 0, "x", now).code(),
            absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->Touch("nobody", "h", now).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->Delete("nobody").code(), absl::StatusCode::kNotFound);
  ASSERT_TRUE(store_->Insert("s2", "hash2", "spec", "state", now).ok());
  ASSERT_TRUE(store_->Delete("s2").ok());
  EXPECT_EQ(store_->Load("s2").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->SessionForToken("hash2").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->CompareAndSwap("s2", "hash2", 0, "x", now).code(),
            absl::StatusCode::kNotFound);
}

TEST_P(SessionStoreContract, FindsASessionByItsTokenHash) {
  ASSERT_TRUE(store_->Insert("a", std::string("\x01\x00\xff", 3), "s", "t", absl::Now()).ok());
  ASSERT_TRUE(store_->Insert("b", "other", "s", "t", absl::Now()).ok());
  EXPECT_EQ(*store_->SessionForToken(std::string("\x01\x00\xff", 3)), "a");
  EXPECT_EQ(*store_->SessionForToken("other"), "b");
  EXPECT_EQ(store_->SessionForToken("none").status().code(), absl::StatusCode::kNotFound);
}

TEST_P(SessionStoreContract, OfManyRacingWritersOfOneVersionExactlyOneWins) {
  ASSERT_TRUE(store_->Insert("race", "h", "spec", "v0", absl::Now()).ok());
  std::atomic<int> wins{0}, aborted{0};
  std::vector<std::thread> writers;
  for (int i = 0; i < 8; ++i) {
    writers.emplace_back([&, i] {
      absl::Status s = store_->CompareAndSwap("race", "h", 0, absl::StrCat("w", i), absl::Now());
      if (s.ok()) ++wins;
      if (s.code() == absl::StatusCode::kAborted) ++aborted;
    });
  }
  for (std::thread& t : writers) t.join();
  EXPECT_EQ(wins.load(), 1);
  EXPECT_EQ(aborted.load(), 7);
  EXPECT_EQ(*store_->Version("race"), 1);
}

TEST_P(SessionStoreContract, MeasuresRecordsAndBytes) {
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(store_->Insert(absl::StrCat("m", i), absl::StrCat("h", i), std::string(100, 's'),
                               std::string(1000, 't'), absl::Now())
                    .ok());
  }
  absl::StatusOr<SessionStore::Usage> usage = store_->Measure();
  ASSERT_TRUE(usage.ok()) << usage.status();
  EXPECT_EQ(usage->records, 5);
  EXPECT_GE(usage->bytes, 5 * 1100);
  EXPECT_LT(usage->bytes, 5 * 4000);
}

INSTANTIATE_TEST_SUITE_P(Stores, SessionStoreContract,
                         ::testing::Values("sqlite", "redis", "redis_sentinel"));

TEST(SqliteStore, CreatesItsFileForTheOwnerOnlyAndDeletesIdleRecords) {
  TempDir dir;
  const std::string path = dir.path() + "/s.db";
  auto store = OpenSessionStore("sqlite:" + path, {});
  ASSERT_TRUE(store.ok()) << store.status();
  struct stat st{};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const absl::Time t0 = absl::FromUnixSeconds(1'800'000'000);
  ASSERT_TRUE((*store)->Insert("old", "h1", "s", "t", t0).ok());
  ASSERT_TRUE((*store)->Insert("touched", "h2", "s", "t", t0).ok());
  ASSERT_TRUE((*store)->Insert("new", "h3", "s", "t", t0 + absl::Hours(1)).ok());
  ASSERT_TRUE((*store)->Touch("touched", "h2", t0 + absl::Hours(1)).ok());
  EXPECT_EQ(*(*store)->DeleteIdle(t0 + absl::Minutes(30)), 1);
  EXPECT_EQ((*store)->Load("old").status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE((*store)->Load("touched").ok());
  EXPECT_TRUE((*store)->Load("new").ok());
}

TEST(SqliteStore, AFileThatIsNotADatabaseIsRefusedNamingIt) {
  TempDir dir;
  const std::string path = dir.path() + "/junk.db";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("this is not an SQLite database, and it is long enough to have a header", f);
  std::fclose(f);
  auto store = OpenSessionStore("sqlite:" + path, {});
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(store.status().message().find(path), std::string::npos) << store.status();
}

TEST(RedisStore, FailsUnavailableAsTheSessionStoreWhileRedisIsDownAndRecoversAfter) {
  LocalRedis redis;
  ASSERT_TRUE(redis.Start());
  SessionStoreOptions options;
  options.timeout = absl::Milliseconds(500);
  auto store = OpenSessionStore(redis.url(), options);
  ASSERT_TRUE(store.ok()) << store.status();
  ASSERT_TRUE((*store)->Insert("kept", "h", "spec", "state", absl::Now()).ok());
  redis.Stop();
  absl::Status down = (*store)->CompareAndSwap("kept", "h", 0, "lost", absl::Now());
  EXPECT_EQ(down.code(), absl::StatusCode::kUnavailable) << down;
  // A store's failure is marked as one and names the store by its role: a
  // client may read it. Its address is the store's name, for the log.
  EXPECT_TRUE(IsSessionStoreError(down)) << down;
  EXPECT_NE(down.message().find("the server's session store"), std::string::npos) << down;
  EXPECT_EQ(down.message().find(redis.url()), std::string::npos) << down;
  EXPECT_EQ((*store)->name(), redis.url());
  EXPECT_EQ((*store)->Load("kept").status().code(), absl::StatusCode::kUnavailable);
  // Back on the same port with the same append-only file: the record is
  // there, unchanged, and the store reconnects by itself.
  ASSERT_TRUE(redis.Start());
  absl::StatusOr<StoredSession> back = (*store)->Load("kept");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->version, 0);
  EXPECT_EQ(back->state, "state");
  EXPECT_TRUE((*store)->CompareAndSwap("kept", "h", 0, "next", absl::Now()).ok());
}

TEST(RedisStore, AuthenticatesWithThePasswordAndSaysSoWhenItIsWrong) {
  LocalRedis redis;
  redis.set_password("correct horse battery staple");
  ASSERT_TRUE(redis.Start());
  SessionStoreOptions good;
  good.password = "correct horse battery staple";
  auto store = OpenSessionStore(redis.url(), good);
  ASSERT_TRUE(store.ok());
  EXPECT_TRUE((*store)->Insert("x", "h", "s", "t", absl::Now()).ok());
  SessionStoreOptions bad;
  bad.password = "wrong";
  auto refused = OpenSessionStore(redis.url(), bad);
  ASSERT_TRUE(refused.ok());  // opening does not connect
  absl::Status s = (*refused)->Load("x").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(s.message().find("authentication failed"), std::string::npos) << s;
  auto none = OpenSessionStore(redis.url(), {});
  EXPECT_EQ((*none)->Load("x").status().code(), absl::StatusCode::kUnavailable);
}

TEST(RedisStore, KeysExpireAfterTheIdleTimeout) {
  LocalRedis redis;
  ASSERT_TRUE(redis.Start());
  SessionStoreOptions options;
  options.idle_timeout = absl::Milliseconds(300);
  auto store = OpenSessionStore(redis.url(), options);
  ASSERT_TRUE((*store)->Insert("brief", "h", "s", "t", absl::Now()).ok());
  EXPECT_TRUE((*store)->Load("brief").ok());
  absl::SleepFor(absl::Milliseconds(700));
  EXPECT_EQ((*store)->Load("brief").status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ((*store)->SessionForToken("h").status().code(), absl::StatusCode::kNotFound);
}

// A Redis primary, two replicas and three sentinels for each test.
class RedisSentinelStore : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(redis_.Start(&error)) << error;
  }
  std::unique_ptr<SessionStore> Open(const SessionStoreOptions& options,
                                     const std::string& url = "") {
    auto store = OpenSessionStore(url.empty() ? redis_.url() : url, options);
    EXPECT_TRUE(store.ok()) << store.status();
    return store.ok() ? *std::move(store) : nullptr;
  }

  LocalSentinels redis_;
};

TEST_F(RedisSentinelStore, AKilledPrimaryIsFollowedToThePromotedReplicaWithEveryAcknowledgedWrite) {
  SessionStoreOptions options;
  options.timeout = absl::Milliseconds(500);
  std::unique_ptr<SessionStore> store = Open(options);
  ASSERT_NE(store, nullptr);
  // Acknowledged writes: each confirmed by the replica (WAIT) before it
  // returned.
  constexpr int kSessions = 20;
  for (int i = 0; i < kSessions; ++i) {
    const std::string id = absl::StrCat("s", i);
    ASSERT_TRUE(store->Insert(id, absl::StrCat("h", i), "spec", "state 0", absl::Now()).ok());
    ASSERT_TRUE(store->CompareAndSwap(id, absl::StrCat("h", i), 0, "state 1", absl::Now()).ok());
  }
  const int old_primary = redis_.primary().port();
  redis_.primary().Kill();
  const auto killed = std::chrono::steady_clock::now();
  // Until a replica is promoted every write fails UNAVAILABLE, naming the
  // store by its role; then the next one goes to the new primary.
  absl::Status last;
  double seconds = 0;
  while (true) {
    last = store->Insert("after", "ha", "spec", "state", absl::Now());
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
    if (last.ok() || seconds > 60) break;
    EXPECT_EQ(last.code(), absl::StatusCode::kUnavailable) << last;
    EXPECT_TRUE(IsSessionStoreError(last)) << last;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(last.ok()) << "no write succeeded within 60 s of the kill: " << last;
  std::fprintf(stderr, "the first write after the primary's kill succeeded %.1f s after it\n",
               seconds);
  EXPECT_TRUE(redis_.IsReplicaPort(redis_.NamedPrimary())) << redis_.NamedPrimary();
  EXPECT_NE(redis_.NamedPrimary(), old_primary);
  for (int i = 0; i < kSessions; ++i) {
    absl::StatusOr<StoredSession> kept = store->Load(absl::StrCat("s", i));
    ASSERT_TRUE(kept.ok()) << kept.status();
    EXPECT_EQ(kept->version, 1);
    EXPECT_EQ(kept->state, "state 1");
  }
}

TEST_F(RedisSentinelStore, AWriteThatNoReplicaConfirmsIsNotAcknowledged) {
  SessionStoreOptions options;
  options.replica_timeout = absl::Milliseconds(200);
  std::unique_ptr<SessionStore> store = Open(options);
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store->Insert("s", "h", "spec", "state", absl::Now()).ok());
  redis_.replica(0).Kill();
  redis_.replica(1).Kill();
  const absl::Status unconfirmed = store->CompareAndSwap("s", "h", 0, "next", absl::Now());
  EXPECT_EQ(unconfirmed.code(), absl::StatusCode::kUnavailable) << unconfirmed;
  EXPECT_NE(unconfirmed.message().find("0 of 1 replicas confirmed the write within 200ms"),
            std::string::npos)
      << unconfirmed;
  // Reads need no replica.
  EXPECT_TRUE(store->Load("s").ok());
  // A store asked for no confirmation acknowledges at once.
  options.replicas = 0;
  std::unique_ptr<SessionStore> unconfirming = Open(options);
  ASSERT_NE(unconfirming, nullptr);
  EXPECT_TRUE(unconfirming->Insert("t", "h2", "spec", "state", absl::Now()).ok());
}

TEST_F(RedisSentinelStore, ASentinelThatIsDownIsPassedOverAndNoneUpIsUnavailableNamingEach) {
  const int dead = FreeLoopbackPort();  // nothing listens there
  const std::string nobody = absl::StrCat("redis-sentinel://127.0.0.1:", dead, "/pomcpe");
  std::unique_ptr<SessionStore> lonely = Open({}, nobody);
  ASSERT_NE(lonely, nullptr);
  const absl::Status none = lonely->Insert("s", "h", "spec", "state", absl::Now());
  EXPECT_EQ(none.code(), absl::StatusCode::kUnavailable) << none;
  EXPECT_TRUE(IsSessionStoreError(none)) << none;
  EXPECT_NE(none.message().find(absl::StrCat("has no primary that a sentinel names (sentinel "
                                             "127.0.0.1:", dead, ": ")),
            std::string::npos)
      << none;

  const std::string url = redis_.url();
  const std::string with_dead_first = absl::StrCat(
      "redis-sentinel://127.0.0.1:", dead, ",", url.substr(std::strlen("redis-sentinel://")));
  std::unique_ptr<SessionStore> store = Open({}, with_dead_first);
  ASSERT_NE(store, nullptr);
  EXPECT_TRUE(store->Insert("s", "h", "spec", "state", absl::Now()).ok());
  EXPECT_TRUE(store->Load("s").ok());
}

TEST(OpenSessionStore, RefusesSpecsOfNoKnownFormAndMemoryIsNoStore) {
  EXPECT_EQ(OpenSessionStore("postgres://x", {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenSessionStore("sqlite:", {}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenSessionStore("redis://host", {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenSessionStore("redis://host:99999", {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenSessionStore("redis://host:6379/x", {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  for (const char* bad : {"redis-sentinel://", "redis-sentinel://host:1", "redis-sentinel://host:1/",
                          "redis-sentinel://host:1,host/name", "redis-sentinel://host:1/name/x",
                          "redis://a:1,b:2"}) {
    EXPECT_EQ(OpenSessionStore(bad, {}).status().code(), absl::StatusCode::kInvalidArgument)
        << bad;
  }
  EXPECT_TRUE(OpenSessionStore("redis-sentinel://a:1,b:2,c:3/name/2", {}).ok());
  auto memory = OpenSessionStore("memory", {});
  ASSERT_TRUE(memory.ok());
  EXPECT_EQ(*memory, nullptr);
}

}  // namespace
}  // namespace pomcpe
