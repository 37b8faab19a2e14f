// Copyright 2026 The pomcpe Authors.
//
// The hostile-client suite's server: a real pomcpe-server process on a
// loopback port with its own state directory, met through the generated
// stubs as any client would. It runs under an address-space cap
// (`prlimit --as`, the `ulimit -v` of one process) so that a request that
// made it allocate without bound fails the test by an allocation failure
// instead of taking the machine's memory. Sanitizer builds run uncapped:
// their shadow memory reserves terabytes of address space.

#ifndef POMCPE_TESTS_HOSTILE_HOSTILE_SERVER_H_
#define POMCPE_TESTS_HOSTILE_HOSTILE_SERVER_H_

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "tests/local_process.h"

namespace pomcpe {
namespace hostile {

namespace v1 = ::pomcpe::v1;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Resident memory now and at its peak, in KiB (/proc/PID/status).
struct Memory {
  long rss_kib = 0;
  long peak_kib = 0;
};
inline Memory MemoryOf(pid_t pid) {
  std::ifstream in(absl::StrCat("/proc/", pid, "/status"));
  Memory m;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) m.rss_kib = std::atol(line.c_str() + 6);
    if (line.rfind("VmHWM:", 0) == 0) m.peak_kib = std::atol(line.c_str() + 6);
  }
  return m;
}

// CPU time the process has used, user and system (/proc/PID/stat).
inline double CpuSecondsOf(pid_t pid) {
  std::ifstream in(absl::StrCat("/proc/", pid, "/stat"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string stat = text.str();
  // Fields after the command name, which is in parentheses and may hold spaces.
  const std::vector<std::string> fields =
      absl::StrSplit(stat.substr(stat.rfind(')') + 2), ' ');
  if (fields.size() < 13) return -1;
  return (std::stod(fields[11]) + std::stod(fields[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

class HostileServer {
 public:
  HostileServer() = default;
  HostileServer(const HostileServer&) = delete;
  HostileServer& operator=(const HostileServer&) = delete;
  // A sanitizer's report in the server's log fails the test that ran it
  // (the server is killed at the end, so its exit code cannot).
  ~HostileServer() {
    const std::string log = Log();
    for (const char* report : {"ERROR: AddressSanitizer", "ERROR: LeakSanitizer",
                               "WARNING: ThreadSanitizer", "runtime error:"}) {
      if (log.find(report) != std::string::npos) {
        ADD_FAILURE() << "the server's log has a sanitizer report:\n" << log;
        break;
      }
    }
  }

  // Starts pomcpe-server with `flags` (after --state_dir in a directory of
  // its own) under an address-space cap of `address_space_bytes` and, when
  // `stack_bytes` > 0, that stack size for every thread that does not set
  // its own (glibc takes the default from RLIMIT_STACK).
  void Start(const std::vector<std::string>& flags,
             int64_t address_space_bytes = int64_t{3} << 30, int64_t stack_bytes = 0) {
    std::vector<std::string> all = {absl::StrCat("--state_dir=", dir_ / "state")};
    all.insert(all.end(), flags.begin(), flags.end());
    std::vector<std::string> wrapper;
    if (!kSanitized) {
      wrapper = {"prlimit", absl::StrCat("--as=", address_space_bytes)};
      if (stack_bytes > 0) wrapper.push_back(absl::StrCat("--stack=", stack_bytes));
      wrapper.push_back("--");
    }
    std::string error;
    ASSERT_TRUE(process_.Start(std::string(POMCPE_BIN_DIR) + "/pomcpe-server", all, log_path(),
                               &error, wrapper))
        << error << "\n" << Log();
    stub_ = NewStub();
  }

  // A stub on a channel of its own (its own connection) with `args`.
  std::unique_ptr<v1::Planner::Stub> NewStub(
      grpc::ChannelArguments args = grpc::ChannelArguments()) const {
    args.SetInt("grpc.use_local_subchannel_pool", 1);
    return v1::Planner::NewStub(grpc::CreateCustomChannel(
        process_.address(), grpc::InsecureChannelCredentials(), args));
  }
  v1::Planner::Stub& stub() { return *stub_; }

  // A context with a deadline, carrying the tokens of the sessions Create made.
  std::unique_ptr<grpc::ClientContext> Context(
      std::chrono::milliseconds timeout = std::chrono::seconds(30)) const {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + timeout);
    for (const std::string& t : tokens_) context->AddMetadata("pomcpe-session-token", t);
    return context;
  }

  // Creates a session that must succeed, and keeps its token.
  v1::Session Create(const v1::CreateSessionRequest& request) {
    v1::Session session;
    const grpc::Status status = stub_->CreateSession(Context().get(), request, &session);
    EXPECT_TRUE(status.ok()) << status.error_code() << " " << status.error_message();
    if (status.ok()) tokens_.push_back(session.session_token());
    return session;
  }

  // The process is still running and answers a call within 5 s.
  bool Answers() {
    if (!process_.running()) return false;
    v1::ListDomainsResponse domains;
    return stub_->ListDomains(Context(std::chrono::seconds(5)).get(), {}, &domains).ok();
  }

  Memory memory() const { return MemoryOf(process_.pid()); }
  double cpu_seconds() const { return CpuSecondsOf(process_.pid()); }
  ServerProcess& process() { return process_; }
  const TempDir& dir() const { return dir_; }
  std::string log_path() const { return dir_ / "server.log"; }
  std::string Log() const {
    std::ifstream in(log_path());
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

 private:
  TempDir dir_;
  ServerProcess process_;
  std::unique_ptr<v1::Planner::Stub> stub_;
  std::vector<std::string> tokens_;
};

// A .pomdp text's preamble with `states` x `actions` x `observations`.
inline std::string Preamble(int states, int actions, int observations,
                            double discount = 0.95) {
  return absl::StrCat("discount: ", discount, "\nvalues: reward\nstates: ", states,
                      "\nactions: ", actions, "\nobservations: ", observations, "\n");
}

inline v1::CreateSessionRequest InlineModel(const std::string& text) {
  v1::CreateSessionRequest request;
  request.set_domain("pomdp_file");
  request.set_model_text(text);
  return request;
}

}  // namespace hostile
}  // namespace pomcpe

#endif  // POMCPE_TESTS_HOSTILE_HOSTILE_SERVER_H_
