// Copyright 2026 The pomcpe Authors.
//
// A replicated Redis that fails over by itself, on loopback, started and
// stopped by the test: a primary, two replicas of it, and three Redis
// Sentinels (Debian's redis-sentinel) that monitor it with a quorum of 2,
// declare it down after 1 s and may fail over every 5 s. Two replicas, so
// that after the primary's death the promoted one still has a replica to
// confirm writes (--session_store_replicas=1). Each process has its own
// port and directory; everything is stopped at the end.

#ifndef POMCPE_TESTS_LOCAL_SENTINEL_H_
#define POMCPE_TESTS_LOCAL_SENTINEL_H_

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "tests/local_process.h"

namespace pomcpe {

// What redis-cli prints for `args` against 127.0.0.1:port ("" on failure).
inline std::string RedisCli(int port, const std::string& args) {
  const std::string command =
      absl::StrCat("timeout 5 redis-cli -p ", port, " ", args, " 2>/dev/null");
  FILE* out = ::popen(command.c_str(), "r");
  if (out == nullptr) return "";
  std::string text;
  char buffer[256];
  while (std::fgets(buffer, sizeof(buffer), out) != nullptr) text += buffer;
  ::pclose(out);
  return text;
}

class LocalSentinels {
 public:
  static constexpr char kMaster[] = "pomcpe";

  LocalSentinels() = default;
  LocalSentinels(const LocalSentinels&) = delete;
  LocalSentinels& operator=(const LocalSentinels&) = delete;
  ~LocalSentinels() {
    for (ChildProcess& s : sentinels_) s.Kill(SIGKILL);
  }

  // Starts the primary, the replicas (and waits until they are in sync) and the
  // sentinels (and waits until each names the primary); false, with *error
  // set, when any of them does not come up within 20 s.
  bool Start(std::string* error) {
    if (!primary_.Start()) return Fail("the primary redis-server did not start", error);
    for (LocalRedis& replica : replicas_) {
      replica.set_args({"--replicaof", "127.0.0.1", absl::StrCat(primary_.port())});
      if (!replica.Start()) return Fail("a replica redis-server did not start", error);
    }
    if (!Until([&] { return InSync(); })) return Fail("the replicas did not sync", error);
    for (size_t i = 0; i < sentinels_.size(); ++i) {
      ports_[i] = FreeLoopbackPort();
      const std::string config = dir_ / absl::StrCat("sentinel", i, ".conf");
      std::ofstream(config) << "port " << ports_[i] << "\nbind 127.0.0.1\ndir " << dir_.path()
                            << "\nsentinel monitor " << kMaster << " 127.0.0.1 "
                            << primary_.port() << " 2\nsentinel down-after-milliseconds "
                            << kMaster << " 1000\nsentinel failover-timeout " << kMaster
                            << " 5000\n";
      if (!sentinels_[i].Start({"redis-sentinel", config},
                               dir_ / absl::StrCat("sentinel", i, ".log"))) {
        return Fail("redis-sentinel did not start (scripts/setup installs it)", error);
      }
    }
    for (int port : ports_) {
      if (!Until([&] { return PrimaryPort(port) == primary_.port(); })) {
        return Fail(absl::StrCat("sentinel on ", port, " does not name the primary"), error);
      }
    }
    // Every sentinel knows the replica and the other sentinels before a
    // test may kill the primary: else no quorum forms.
    for (int port : ports_) {
      if (!Until([&] {
            const std::string info = RedisCli(port, absl::StrCat("sentinel master ", kMaster));
            return info.find("num-other-sentinels\n2\n") != std::string::npos &&
                   info.find("num-slaves\n2\n") != std::string::npos;
          })) {
        return Fail(absl::StrCat("sentinel on ", port, " does not see the others"), error);
      }
    }
    return true;
  }

  // redis-sentinel://127.0.0.1:S1,127.0.0.1:S2,127.0.0.1:S3/pomcpe
  std::string url() const {
    std::vector<std::string> addresses;
    for (int port : ports_) addresses.push_back(absl::StrCat("127.0.0.1:", port));
    return absl::StrCat("redis-sentinel://", absl::StrJoin(addresses, ","), "/", kMaster);
  }

  // The port the sentinel on `sentinel_port` names as the primary (0: none).
  static int PrimaryPort(int sentinel_port) {
    const std::string answer =
        RedisCli(sentinel_port, absl::StrCat("sentinel get-master-addr-by-name ", kMaster));
    const size_t newline = answer.find('\n');
    if (newline == std::string::npos) return 0;
    return std::atoi(answer.c_str() + newline + 1);
  }
  int NamedPrimary() const { return PrimaryPort(ports_[0]); }

  // Both replicas of the first primary are online.
  bool InSync() const {
    const std::string info = RedisCli(primary_.port(), "info replication");
    int online = 0;
    for (size_t at = 0; (at = info.find("state=online", at)) != std::string::npos; ++at) ++online;
    return online == 2;
  }

  // The first primary, and its replicas (one of which a failover promotes).
  LocalRedis& primary() { return primary_; }
  LocalRedis& replica(int i) { return replicas_[i]; }
  bool IsReplicaPort(int port) const {
    return port == replicas_[0].port() || port == replicas_[1].port();
  }
  const std::array<int, 3>& sentinel_ports() const { return ports_; }

 private:
  template <typename Condition>
  static bool Until(Condition condition) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      if (condition()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  static bool Fail(const std::string& why, std::string* error) {
    *error = why;
    return false;
  }

  TempDir dir_;
  LocalRedis primary_;
  std::array<LocalRedis, 2> replicas_;
  std::array<int, 3> ports_{};
  std::array<ChildProcess, 3> sentinels_;
};

}  // namespace pomcpe

#endif  // POMCPE_TESTS_LOCAL_SENTINEL_H_
