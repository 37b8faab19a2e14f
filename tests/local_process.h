// Copyright 2026 The pomcpe Authors.
//
// Real processes that tests start and stop themselves: a free loopback
// port, a child process by argv (stopped by pid, SIGKILL at the end), and a
// redis-server in its own temporary directory.

#ifndef POMCPE_TESTS_LOCAL_PROCESS_H_
#define POMCPE_TESTS_LOCAL_PROCESS_H_

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"

extern char** environ;

namespace pomcpe {

// A port nothing listens on at the moment of asking (the kernel's pick for
// a socket bound to port 0 on 127.0.0.1, which is then closed).
inline int FreeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  socklen_t size = sizeof(address);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size);
  ::close(fd);
  return ntohs(address.sin_port);
}

// True once something accepts connections on 127.0.0.1:port.
inline bool Listening(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
  ::close(fd);
  return ok;
}

// A directory of its own under /tmp, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    char dir[] = "/tmp/pomcpe-test-XXXXXX";
    path_ = ::mkdtemp(dir);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// A child process; killed (SIGKILL) and reaped when this goes away.
class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() { Kill(SIGKILL); }

  // Starts argv[0] (searched on PATH) with stdout and stderr to `log`.
  bool Start(const std::vector<std::string>& argv, const std::string& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
    return rc == 0;
  }

  // Waits for the process to end by itself; its exit code, or 128 + the
  // signal that ended it.
  int Wait() {
    if (pid_ <= 0) return -1;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  // Sends `signal` and waits for the process to end.
  void Kill(int signal) {
    if (pid_ <= 0) return;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

// A throwaway redis-server on a free loopback port, its files (append-only
// on) in a temporary directory of its own, removed at the end.
class LocalRedis {
 public:
  ~LocalRedis() { Stop(); }

  // Starts it (on the same port and files as before, after a Stop); false
  // when it does not listen within 10 s.
  bool Start() {
    if (port_ == 0) port_ = FreeLoopbackPort();
    extra_.clear();
    if (!password_.empty()) extra_ = {"--requirepass", password_};
    std::vector<std::string> argv = {"redis-server", "--port", absl::StrCat(port_), "--bind",
                                     "127.0.0.1", "--dir", dir_.path(), "--save", "",
                                     "--appendonly", "yes", "--daemonize", "no"};
    argv.insert(argv.end(), extra_.begin(), extra_.end());
    argv.insert(argv.end(), args_.begin(), args_.end());
    if (!process_.Start(argv, dir_ / "redis.log")) return false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < deadline) {
      if (Listening(port_) && Pong()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  // Ready means answering PING with PONG: while it loads its append-only
  // file Redis listens but answers LOADING.
  bool Pong() const {
    std::string command = absl::StrCat("redis-cli -p ", port_, " --no-auth-warning");
    if (!password_.empty()) absl::StrAppend(&command, " -a '", password_, "'");
    absl::StrAppend(&command, " ping 2>/dev/null");
    FILE* out = ::popen(command.c_str(), "r");
    if (out == nullptr) return false;
    char line[64] = {};
    const bool pong = std::fgets(line, sizeof(line), out) != nullptr &&
                      std::string(line).rfind("PONG", 0) == 0;
    ::pclose(out);
    return pong;
  }
  // SIGTERM: Redis writes its append-only file and exits.
  void Stop() { process_.Kill(SIGTERM); }
  void set_password(std::string p) { password_ = std::move(p); }
  // More redis-server arguments for the next Start (--replicaof HOST PORT).
  void set_args(std::vector<std::string> args) { args_ = std::move(args); }
  // SIGKILL: what a machine's death looks like to the others.
  void Kill() { process_.Kill(SIGKILL); }
  bool running() const { return process_.running(); }

  std::string url() const { return absl::StrCat("redis://127.0.0.1:", port_); }
  int port() const { return port_; }

 private:
  TempDir dir_;  // destroyed after process_, which is stopped first
  int port_ = 0;
  std::string password_;
  std::vector<std::string> extra_;
  std::vector<std::string> args_;
  ChildProcess process_;
};

// A pomcpe-server process on a free loopback port, its output in `log`.
class ServerProcess {
 public:
  // Starts `binary` with --address=127.0.0.1:0 and `flags`, through
  // `wrapper` when given (a command that execs its arguments, such as
  // prlimit); false (and the log's text in *error) when it prints no
  // address within 20 s.
  bool Start(const std::string& binary, const std::vector<std::string>& flags,
             const std::string& log, std::string* error,
             const std::vector<std::string>& wrapper = {}) {
    std::vector<std::string> argv = wrapper;
    argv.push_back(binary);
    argv.push_back("--address=127.0.0.1:0");
    argv.insert(argv.end(), flags.begin(), flags.end());
    std::filesystem::remove(log);
    if (!process_.Start(argv, log)) {
      *error = "cannot start " + binary;
      return false;
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      FILE* f = std::fopen(log.c_str(), "r");
      char line[256] = {};
      while (f != nullptr && std::fgets(line, sizeof(line), f) != nullptr) {
        const std::string text(line);
        constexpr char kPrefix[] = "listening on 127.0.0.1:";
        if (text.rfind(kPrefix, 0) == 0 && text.back() == '\n') {
          port_ = std::atoi(text.c_str() + sizeof(kPrefix) - 1);
          std::fclose(f);
          return true;
        }
      }
      if (f != nullptr) std::fclose(f);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    *error = "no address in " + log;
    return false;
  }
  void Kill(int signal) { process_.Kill(signal); }
  // Sends `signal` without waiting; Wait() then collects the exit.
  void Signal(int signal) {
    if (process_.running()) ::kill(process_.pid(), signal);
  }
  int Wait() { return process_.Wait(); }
  bool running() const { return process_.running(); }
  pid_t pid() const { return process_.pid(); }
  int port() const { return port_; }
  std::string address() const { return absl::StrCat("127.0.0.1:", port_); }

 private:
  ChildProcess process_;
  int port_ = 0;
};

}  // namespace pomcpe

#endif  // POMCPE_TESTS_LOCAL_PROCESS_H_
