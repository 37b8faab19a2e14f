// Copyright 2026 The pomcpe Authors.
//
// Failover end to end, every part real and on loopback: a redis-server,
// three pomcpe-server replicas on it, nginx in front with the project's
// docker/nginx/pomcpe.conf, and `pomcpe run` through nginx. One replica
// that holds sessions is SIGKILLed while episodes are in flight: every
// episode completes, every session's stored history is exactly what the
// client sent (no step lost, none applied twice), and the returns match a
// run without the kill within their standard errors.

#include <signal.h>

#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "pomcpe/v1/session_record.pb.h"
#include "pomcpe/v1/summary.pb.h"
#include "server/session_record.h"
#include "store/session_store.h"
#include "tests/local_process.h"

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
    ASSERT_TRUE(redis_.Start()) << "redis-server did not start (scripts/setup installs it)";
    std::string error;
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(replicas_[i].Start(Bin("pomcpe-server"),
                                     {"--session_store=" + redis_.url(), "--v=1"},
                                     Log(i), &error))
          << error;
    }
    StartNginx();
  }
  void TearDown() override {
    nginx_.Kill(SIGTERM);
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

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

  // `pomcpe run` through nginx, started (not waited for).
  void StartRun(ChildProcess& run, const std::string& name) {
    ASSERT_TRUE(run.Start({Bin("pomcpe"), absl::StrCat("--server=127.0.0.1:", nginx_port_),
                           "run", "--domain=long_hallway", "--params=k1=1,k2=1",
                           "--episodes=16", "--parallel=4", "--sims_per_step=4000", "--seed=3",
                           "--json", "--keep_sessions", "--retry_for=30s",
                           "--history_out=" + dir_ + "/" + name + ".history"},
                          dir_ + "/" + name + ".out"));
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
    absl::StatusOr<std::unique_ptr<SessionStore>> store = OpenSessionStore(redis_.url(), {});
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

  static int PlansServed(const std::string& log) {
    const std::string text = Read(log);
    int n = 0;
    for (size_t at = 0; (at = text.find("method=Plan ", at)) != std::string::npos; ++at) ++n;
    return n;
  }

  std::string dir_;
  LocalRedis redis_;
  ServerProcess replicas_[3];
  ChildProcess nginx_;
  int nginx_port_ = 0;
};

TEST_F(Failover, EpisodesRideThroughAReplicaSigkilledMidRun) {
  ChildProcess calm;
  StartRun(calm, "calm");
  ASSERT_EQ(calm.Wait(), 0) << Read(dir_ + "/calm.out");
  const v1::ExperimentSummary baseline = Summary("calm");
  ASSERT_EQ(baseline.episodes(), 16);
  ExpectStoredHistories("calm", 16);
  // The hash spreads sessions: more than one replica served Plans.
  int serving = 0;
  for (int i = 0; i < 3; ++i) serving += PlansServed(Log(i)) > 0;
  EXPECT_GE(serving, 2);

  std::vector<int> before(3);
  for (int i = 0; i < 3; ++i) before[i] = PlansServed(Log(i));
  ChildProcess run;
  StartRun(run, "killed");
  // Once the run is well under way, kill the replica serving the most.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int busiest = 0, served = 0;
  while (std::chrono::steady_clock::now() < give_up) {
    served = 0;
    for (int i = 0; i < 3; ++i) {
      const int n = PlansServed(Log(i)) - before[i];
      served += n;
      if (n > PlansServed(Log(busiest)) - before[busiest]) busiest = i;
    }
    if (served >= 60) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GE(served, 60) << "the run did not get going";
  replicas_[busiest].Kill(SIGKILL);
  ASSERT_EQ(run.Wait(), 0) << Read(dir_ + "/killed.out");
  const v1::ExperimentSummary killed = Summary("killed");
  ASSERT_EQ(killed.episodes(), 16);
  ExpectStoredHistories("killed", 16);
  // The survivors served the rest.
  int after_kill = 0;
  for (int i = 0; i < 3; ++i) {
    if (i != busiest) after_kill += PlansServed(Log(i));
  }
  EXPECT_GT(after_kill, 0);
  // A restored session replans from a fresh root, so the episodes need not
  // be the same; their returns must agree within the standard errors (and
  // a step's worth of discounting when both runs are near deterministic).
  const double spread = std::sqrt(baseline.se_discounted() * baseline.se_discounted() +
                                  killed.se_discounted() * killed.se_discounted());
  EXPECT_LE(std::abs(baseline.mean_discounted() - killed.mean_discounted()), 3 * spread + 1.0)
      << "calm " << baseline.mean_discounted() << " +- " << baseline.se_discounted()
      << ", killed " << killed.mean_discounted() << " +- " << killed.se_discounted();
  std::cerr << "replica " << busiest << " killed after " << served << " Plans; discounted return "
            << baseline.mean_discounted() << " +- " << baseline.se_discounted() << " calm, "
            << killed.mean_discounted() << " +- " << killed.se_discounted() << " with the kill\n";
}

}  // namespace
}  // namespace pomcpe
