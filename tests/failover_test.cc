// Copyright 2026 The pomcpe Authors.
//
// Failover end to end, every part real and on loopback: a session store
// (one redis-server, or a Redis primary, its replica and three sentinels),
// three pomcpe-server replicas on it, nginx in front with the project's
// docker/nginx/pomcpe.conf, and `pomcpe run` through nginx. A process is
// SIGKILLed while episodes are in flight (a pomcpe replica that holds
// sessions, the store's primary, or both): every episode completes, every
// session's stored history is exactly what the client sent (no step lost,
// none applied twice), and the returns match a run without the kill within
// their standard errors.

#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/time/time.h"
#include "google/protobuf/util/json_util.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "pomcpe/v1/session_record.pb.h"
#include "pomcpe/v1/summary.pb.h"
#include "server/session_record.h"
#include "store/session_store.h"
#include "tests/local_process.h"
#include "tests/local_sentinel.h"

namespace pomcpe {
namespace {

std::string Bin(const std::string& name) { return std::string(POMCPE_BIN_DIR) + "/" + name; }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class Failover : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir[] = "/tmp/pomcpe-failover-XXXXXX";
    dir_ = ::mkdtemp(dir);
    std::string error;
    if (Replicated()) {
      ASSERT_TRUE(sentinels_.Start(&error)) << error;
      store_url_ = sentinels_.url();
    } else {
      ASSERT_TRUE(redis_.Start()) << "redis-server did not start (scripts/setup installs it)";
      store_url_ = redis_.url();
    }
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(StartReplica(i, 0, &error)) << error;
    StartNginx();
  }
  void TearDown() override {
    nginx_.Kill(SIGTERM);
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  // Replica i on `port` (0: any free one).
  bool StartReplica(int i, int port, std::string* error) {
    return replicas_[i].Start(Bin("pomcpe-server"),
                              {"--session_store=" + store_url_, "--v=1",
                               absl::StrCat("--address=127.0.0.1:", port)},
                              Log(i), error);
  }

  // A replicated store (Sentinel) rather than one redis-server.
  virtual bool Replicated() const { return false; }

  std::string Log(int replica) const { return absl::StrCat(dir_, "/replica", replica, ".log"); }

  // The project's config, its replicas and listener moved to this test's
  // loopback ports, inside a main file that keeps everything in dir_.
  void StartNginx() {
    std::string site = Read(std::string(POMCPE_SOURCE_DIR) + "/docker/nginx/pomcpe.conf");
    ASSERT_NE(site.find("server replica1:50051"), std::string::npos);
    for (int i = 0; i < 3; ++i) {
      site = std::regex_replace(site, std::regex(absl::StrCat("replica", i + 1, ":50051")),
                                replicas_[i].address());
    }
    nginx_port_ = FreeLoopbackPort();
    site = std::regex_replace(site, std::regex("listen 50051"),
                              absl::StrCat("listen 127.0.0.1:", nginx_port_));
    const std::string& d = dir_;
    std::ofstream(d + "/nginx.conf")
        << "daemon off;\nworker_processes 1;\npid " << d << "/nginx.pid;\nerror_log " << d
        << "/error.log;\nevents { worker_connections 256; }\nhttp {\n  access_log " << d
        << "/access.log;\n  client_body_temp_path " << d << "/body;\n  proxy_temp_path " << d
        << "/proxy;\n  fastcgi_temp_path " << d << "/fastcgi;\n  uwsgi_temp_path " << d
        << "/uwsgi;\n  scgi_temp_path " << d << "/scgi;\n"
        << site << "}\n";
    const std::string nginx =
        std::filesystem::exists("/usr/sbin/nginx") ? "/usr/sbin/nginx" : "nginx";
    ASSERT_TRUE(nginx_.Start({nginx, "-c", d + "/nginx.conf", "-p", d}, d + "/nginx.out"));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!Listening(nginx_port_) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(Listening(nginx_port_)) << Read(d + "/nginx.out") << Read(d + "/error.log");
  }

  // `pomcpe run` through nginx, started (not waited for), with the CLI's
  // own retry: a failover must fit in its default.
  void StartRun(ChildProcess& run, const std::string& name, int episodes = kEpisodes) {
    ASSERT_TRUE(run.Start({Bin("pomcpe"), absl::StrCat("--server=127.0.0.1:", nginx_port_),
                           "run", "--domain=long_hallway", "--params=k1=1,k2=1",
                           absl::StrCat("--episodes=", episodes), "--parallel=4",
                           "--sims_per_step=4000", "--seed=3", "--json", "--keep_sessions",
                           "--history_out=" + dir_ + "/" + name + ".history"},
                          dir_ + "/" + name + ".out"));
  }

  // The calm run every other is compared with: all its episodes, each
  // stored as sent, spread over more than one replica.
  v1::ExperimentSummary RunCalm() {
    ChildProcess calm;
    StartRun(calm, "calm");
    EXPECT_EQ(calm.Wait(), 0) << Read(dir_ + "/calm.out");
    const v1::ExperimentSummary baseline = Summary("calm");
    EXPECT_EQ(baseline.episodes(), kEpisodes);
    ExpectStoredHistories("calm", kEpisodes);
    int serving = 0;
    for (int i = 0; i < 3; ++i) serving += PlansServed(Log(i)) > 0;
    EXPECT_GE(serving, 2) << "the hash did not spread the sessions";
    return baseline;
  }

  // Waits until `plans` more Plans than `before` were served; the index of
  // the replica that served the most of them.
  int WhenUnderWay(const std::vector<int>& before, int plans) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    int busiest = 0, served = 0;
    while (std::chrono::steady_clock::now() < give_up) {
      served = 0;
      for (int i = 0; i < 3; ++i) {
        const int n = PlansServed(Log(i)) - before[i];
        served += n;
        if (n > PlansServed(Log(busiest)) - before[busiest]) busiest = i;
      }
      if (served >= plans) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_GE(served, plans) << "the run did not get going";
    return busiest;
  }

  std::vector<int> PlansServedNow() {
    std::vector<int> served(3);
    for (int i = 0; i < 3; ++i) served[i] = PlansServed(Log(i));
    return served;
  }
  int AdvancesApplied() {
    int n = 0;
    for (int i = 0; i < 3; ++i) n += Count(Log(i), "method=Advance session=", " code=0 ");
    return n;
  }

  // A restored session replans from a fresh root, so the episodes need not
  // be the same; their returns must agree within the standard errors (and
  // a step's worth of discounting when both runs are near deterministic).
  static void ExpectSameReturns(const v1::ExperimentSummary& calm,
                                const v1::ExperimentSummary& other) {
    const double spread = std::sqrt(calm.se_discounted() * calm.se_discounted() +
                                    other.se_discounted() * other.se_discounted());
    EXPECT_LE(std::abs(calm.mean_discounted() - other.mean_discounted()), 3 * spread + 1.0)
        << "calm " << calm.mean_discounted() << " +- " << calm.se_discounted() << ", other "
        << other.mean_discounted() << " +- " << other.se_discounted();
  }

  v1::ExperimentSummary Summary(const std::string& name) {
    // The JSON summary is the output's last line (the progress bar is on a
    // terminal only).
    std::string text = Read(dir_ + "/" + name + ".out");
    std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
    v1::ExperimentSummary summary;
    EXPECT_FALSE(lines.empty());
    if (lines.empty()) return summary;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(lines.back(), &summary).ok())
        << text;
    return summary;
  }

  // Every episode's session holds in the store exactly the steps the client
  // sent, in order.
  void ExpectStoredHistories(const std::string& name, int episodes) {
    absl::StatusOr<std::unique_ptr<SessionStore>> store = OpenSessionStore(store_url_, {});
    ASSERT_TRUE(store.ok());
    std::vector<std::string> lines =
        absl::StrSplit(Read(dir_ + "/" + name + ".history"), '\n', absl::SkipEmpty());
    ASSERT_EQ(static_cast<int>(lines.size()), episodes);
    for (const std::string& line : lines) {
      std::vector<std::string> sent = absl::StrSplit(line, ' ');
      const std::string id = sent[0];
      sent.erase(sent.begin());
      absl::StatusOr<StoredSession> record = (*store)->Load(id);
      ASSERT_TRUE(record.ok()) << record.status();
      v1::SessionState state;
      ASSERT_TRUE(Unseal(record->state, id, &state).ok());
      std::vector<std::string> stored;
      for (const v1::SessionStep& step : state.history()) {
        stored.push_back(absl::StrCat(step.action(), ":", step.observation()));
      }
      EXPECT_EQ(stored, sent) << "session " << id;
      EXPECT_EQ(state.steps(), static_cast<int>(sent.size()));
    }
  }

  static int PlansServed(const std::string& log) { return Count(log, "method=Plan ", ""); }
  // Lines of `log` holding `what` and, after it, `and_then`.
  static int Count(const std::string& log, const std::string& what, const std::string& and_then) {
    int n = 0;
    for (absl::string_view line : absl::StrSplit(Read(log), '\n')) {
      const size_t at = line.find(what);
      n += at != absl::string_view::npos && line.find(and_then, at) != absl::string_view::npos;
    }
    return n;
  }

  static constexpr int kEpisodes = 16;
  std::string dir_;
  LocalRedis redis_;
  LocalSentinels sentinels_;
  std::string store_url_;
  ServerProcess replicas_[3];
  ChildProcess nginx_;
  int nginx_port_ = 0;
};

TEST_F(Failover, EpisodesRideThroughAReplicaSigkilledMidRun) {
  const v1::ExperimentSummary baseline = RunCalm();
  const std::vector<int> before = PlansServedNow();
  ChildProcess run;
  StartRun(run, "killed");
  const int busiest = WhenUnderWay(before, 60);
  replicas_[busiest].Kill(SIGKILL);
  ASSERT_EQ(run.Wait(), 0) << Read(dir_ + "/killed.out");
  const v1::ExperimentSummary killed = Summary("killed");
  ASSERT_EQ(killed.episodes(), kEpisodes);
  ExpectStoredHistories("killed", kEpisodes);
  // The survivors served the rest.
  int after_kill = 0;
  for (int i = 0; i < 3; ++i) {
    if (i != busiest) after_kill += PlansServed(Log(i));
  }
  EXPECT_GT(after_kill, 0);
  ExpectSameReturns(baseline, killed);
  std::cerr << "replica " << busiest << " killed; discounted return "
            << baseline.mean_discounted() << " +- " << baseline.se_discounted() << " calm, "
            << killed.mean_discounted() << " +- " << killed.se_discounted() << " with the kill\n";
}

// With no replica to take a call, nginx's own answer is gRPC's UNAVAILABLE,
// which clients retry, and not an HTTP error page that a gRPC client reads
// as INTERNAL and gives up on (docker/nginx/pomcpe.conf's error_page).
TEST_F(Failover, ACallNoReplicaTakesIsUnavailableThroughNginx) {
  for (ServerProcess& replica : replicas_) replica.Kill(SIGKILL);
  auto stub = v1::Planner::NewStub(grpc::CreateChannel(
      absl::StrCat("127.0.0.1:", nginx_port_), grpc::InsecureChannelCredentials()));
  for (int i = 0; i < 3; ++i) {  // refused, then marked down: each the same
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::ListDomainsResponse response;
    const grpc::Status status = stub->ListDomains(&context, {}, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE) << status.error_message();
    EXPECT_EQ(status.error_message(), "no replica answered (nginx)");
  }
}

// An upgrade without downtime: each replica in turn is stopped with SIGTERM
// (it takes no new calls and finishes those in flight) and started again on
// its address, while episodes run through nginx.
TEST_F(Failover, EpisodesRideThroughARollingRestartOfEveryReplica) {
  const v1::ExperimentSummary baseline = RunCalm();
  const std::vector<int> before = PlansServedNow();
  constexpr int kLongRun = 64;
  ChildProcess run;
  StartRun(run, "rolling", kLongRun);
  WhenUnderWay(before, 30);
  int restarted = 0;
  for (int i = 0; i < 3 && run.running(); ++i) {
    const int port = replicas_[i].port();
    const auto stop = std::chrono::steady_clock::now();
    replicas_[i].Signal(SIGTERM);
    EXPECT_EQ(replicas_[i].Wait(), 0) << Read(Log(i));
    std::fprintf(stderr, "replica %d stopped %.2f s after its SIGTERM\n", i,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - stop).count());
    std::string error;
    ASSERT_TRUE(StartReplica(i, port, &error)) << error;
    ++restarted;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  EXPECT_EQ(restarted, 3) << "the run ended before every replica was restarted";
  ASSERT_EQ(run.Wait(), 0) << Read(dir_ + "/rolling.out");
  const v1::ExperimentSummary rolled = Summary("rolling");
  ASSERT_EQ(rolled.episodes(), kLongRun);
  ExpectStoredHistories("rolling", kLongRun);
  ExpectSameReturns(baseline, rolled);
}

// The same deployment on a Redis primary, its replica and three sentinels:
// the primary's death is a failover, not an outage.
class StoreFailover : public Failover {
 protected:
  bool Replicated() const override { return true; }

  // Kills the store's primary once the run is under way, and (when
  // `replica_too`) the busiest pomcpe replica `replica_after` later, while
  // the sentinels are still electing; then checks the run as a calm one.
  void RunThroughAPrimaryKill(bool replica_too, absl::Duration replica_after) {
    const v1::ExperimentSummary baseline = RunCalm();
    const std::vector<int> before = PlansServedNow();
    ChildProcess run;
    StartRun(run, "killed");
    const int busiest = WhenUnderWay(before, 60);
    const int applied = AdvancesApplied();
    const int old_primary = sentinels_.primary().port();
    sentinels_.primary().Kill();
    const auto killed_at = std::chrono::steady_clock::now();
    if (replica_too) {
      std::this_thread::sleep_for(absl::ToChronoMilliseconds(replica_after));
      replicas_[busiest].Kill(SIGKILL);
    }
    // The first Advance any replica applies after the kill went to the
    // promoted replica.
    double served_again = -1;
    while (run.running() && served_again < 0) {
      if (AdvancesApplied() > applied) {
        served_again =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_EQ(run.Wait(), 0) << Read(dir_ + "/killed.out");
    EXPECT_GT(served_again, 0) << "the run ended before the store had a primary again";
    // The replicas felt the kill: some call failed on the store meanwhile
    // (and the client's retry carried the episode through).
    int store_errors = 0;
    for (int i = 0; i < 3; ++i) store_errors += Count(Log(i), "store error:", "");
    EXPECT_GT(store_errors, 0);
    EXPECT_NE(sentinels_.NamedPrimary(), old_primary) << "no failover happened";
    EXPECT_TRUE(sentinels_.IsReplicaPort(sentinels_.NamedPrimary())) << sentinels_.NamedPrimary();
    const v1::ExperimentSummary killed = Summary("killed");
    ASSERT_EQ(killed.episodes(), kEpisodes);
    ExpectStoredHistories("killed", kEpisodes);
    ExpectSameReturns(baseline, killed);
    std::fprintf(stderr,
                 "store primary killed%s; the first Advance applied after it %.1f s later; "
                 "discounted return %.2f +- %.2f calm, %.2f +- %.2f with the kill\n",
                 replica_too ? absl::StrCat(" and pomcpe replica ", busiest, " ",
                                            absl::FormatDuration(replica_after), " after it")
                                   .c_str()
                             : "",
                 served_again, baseline.mean_discounted(), baseline.se_discounted(),
                 killed.mean_discounted(), killed.se_discounted());
  }
};

TEST_F(StoreFailover, EpisodesRideThroughTheStorePrimarySigkilledMidRun) {
  RunThroughAPrimaryKill(/*replica_too=*/false, absl::ZeroDuration());
}

// The sentinels take at least their down-after-milliseconds (1 s) to agree
// the primary is gone: half a second after its death no replica is promoted.
TEST_F(StoreFailover, EpisodesRideThroughAPomcpeReplicaKilledDuringTheStoreFailover) {
  RunThroughAPrimaryKill(/*replica_too=*/true, absl::Milliseconds(500));
}

}  // namespace
}  // namespace pomcpe
