// Copyright 2026 The pomcpe Authors.
//
// pomcpe-server: serves pomcpe.v1.Planner. Prints "listening on HOST:PORT"
// as its first line on stdout (with --address=...:0 the port is the one
// picked), and exits 0 after SIGTERM or SIGINT once in-flight calls have
// finished or been cancelled.

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "domains/plugins.h"
#include "port/usage.h"
#include "server/metered_store.h"
#include "server/metrics.h"
#include "server/server.h"
#include "store/session_store.h"

ABSL_FLAG(std::string, address, "127.0.0.1:50051",
          "host:port to listen on; port 0 picks a free one");
ABSL_FLAG(int, max_sessions, 1000,
          "sessions held in memory at most; with a session store the least recently used "
          "idle one leaves memory (it stays stored) to make room, with --session_store=memory "
          "CreateSession is refused instead");
ABSL_FLAG(int64_t, max_nodes_per_session, 2000000,
          "belief nodes per session tree; the tree stops growing there (0: unlimited)");
ABSL_FLAG(absl::Duration, max_budget, absl::Seconds(60), "longest time budget a Plan may ask");
ABSL_FLAG(absl::Duration, session_idle_timeout, absl::Minutes(30),
          "sessions idle this long are deleted (0: never)");
ABSL_FLAG(std::string, domain_plugins, "", pomcpe::kDomainPluginsHelp);
ABSL_FLAG(std::string, models_dir, "",
          "directory of .pomdp files that sessions may name (domain pomdp_file, "
          "params path=RELATIVE); empty: model files only inline");
ABSL_FLAG(int64_t, max_model_bytes, int64_t{8} << 20,
          "largest .pomdp model accepted, inline or from --models_dir; what a model may "
          "expand to (rows, non-zero entries, rewards, load work) scales with it");
ABSL_FLAG(absl::Duration, max_model_load_time, absl::Seconds(10),
          "longest a model may take to parse and compile for one call");
ABSL_FLAG(absl::Duration, stalled_stream_timeout, absl::Seconds(2),
          "a PlanStream whose client takes no message for this long is cancelled");
ABSL_FLAG(std::string, auth_token_file, "",
          "file with a token every Planner call must send as 'authorization: Bearer "
          "TOKEN' (health checks stay open); empty: no server-wide token");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain: serve TLS only (with --tls_key)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA certificates: require and verify client certificates (mutual TLS)");
ABSL_FLAG(int, threads, 0, "threads serving RPCs (0: gRPC's default)");
ABSL_FLAG(int, search_slots, 0,
          "cores searches use at once (a Plan with search_threads = k takes k); the others "
          "wait their turn in ~1 ms slices, so deadlines hold under load (0: one per core, "
          "-1: no limit)");
ABSL_FLAG(int, max_search_threads, 0,
          "most threads a session's Plan may search with (planner.search_threads; 0: cores)");
ABSL_FLAG(absl::Duration, search_slice, absl::Milliseconds(2),
          "how long a search keeps its slot while other Plans wait for one");
ABSL_FLAG(bool, background_searches, false,
          "run searches at background CPU priority (SCHED_IDLE) on their own threads, so "
          "that handling RPCs preempts them; only where the cores are the server's own (a "
          "dedicated host, a container's cgroup): a background search gets no CPU while "
          "other processes are busy (default false: searches run on the RPC's thread)");
ABSL_FLAG(absl::Duration, deadline_margin, absl::Milliseconds(20),
          "a search stops this long before the caller's deadline (or a fifth of the "
          "time left, if less) so the answer arrives in time");
ABSL_FLAG(int, v, 0, "verbosity: 1 logs one line per RPC on stderr");
ABSL_FLAG(std::string, metrics_address, "",
          "HOST:PORT to serve Prometheus metrics on, at /metrics (port 0 picks one); "
          "empty: no metrics");
ABSL_FLAG(std::string, session_store, "",
          "where sessions outlive the process: memory (not at all), sqlite:PATH, "
          "redis://HOST:PORT[/DB] (shared by replicas), or "
          "redis-sentinel://HOST:PORT[,HOST:PORT...]/MASTER_NAME[/DB] (the primary Redis "
          "Sentinel names, followed through failovers); empty: sqlite:STATE_DIR/sessions.db");
ABSL_FLAG(int, session_store_replicas, -1,
          "Redis: replicas that must confirm each CreateSession, Advance and DeleteSession "
          "write (WAIT) before it is acknowledged, else the call fails UNAVAILABLE; -1: 1 with "
          "redis-sentinel://, 0 with redis://");
ABSL_FLAG(absl::Duration, session_store_replica_timeout, absl::Seconds(1),
          "Redis: how long a write waits for --session_store_replicas to confirm it");
ABSL_FLAG(absl::Duration, shutdown_grace, absl::Seconds(2),
          "after SIGTERM or SIGINT, how long calls in flight may finish before they are "
          "cancelled (UNAVAILABLE, which clients retry); no new call is taken meanwhile. "
          "Longer than the Plans' budgets for an upgrade that cuts none");
ABSL_FLAG(std::string, state_dir, "pomcpe-state",
          "directory of the default SQLite session store (created mode 0700)");
ABSL_FLAG(std::string, session_store_password_file, "",
          "file holding the Redis password (AUTH) of a redis:// session store");

namespace {

volatile std::sig_atomic_t g_signal = 0;
void OnSignal(int sig) { g_signal = sig; }

// The session store the flags name (null for memory). A Redis that is not
// up yet is not an error: replicas may start before it, and calls fail
// UNAVAILABLE until it answers.
absl::StatusOr<std::shared_ptr<pomcpe::SessionStore>> OpenStore(
    const pomcpe::ServiceLimits& limits) {
  std::string spec = absl::GetFlag(FLAGS_session_store);
  if (spec.empty()) {
    const std::filesystem::path dir = absl::GetFlag(FLAGS_state_dir);
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) {
      return absl::InvalidArgumentError(
          absl::StrCat("--state_dir ", dir.string(), " cannot be created: ", error.message()));
    }
    std::filesystem::permissions(dir, std::filesystem::perms::owner_all, error);
    spec = absl::StrCat("sqlite:", (dir / "sessions.db").string());
  }
  pomcpe::SessionStoreOptions options;
  options.idle_timeout = limits.sessions.idle_timeout;
  options.replicas = absl::GetFlag(FLAGS_session_store_replicas);
  options.replica_timeout = absl::GetFlag(FLAGS_session_store_replica_timeout);
  if (options.replicas < -1 || options.replica_timeout <= absl::ZeroDuration()) {
    return absl::InvalidArgumentError(
        "--session_store_replicas must be -1 (the store's default) or >= 0, and "
        "--session_store_replica_timeout positive");
  }
  if (const std::string path = absl::GetFlag(FLAGS_session_store_password_file); !path.empty()) {
    std::ifstream in(path);
    if (!std::getline(in, options.password) || options.password.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--session_store_password_file ", path, " must hold the password on its first line"));
    }
  }
  absl::StatusOr<std::unique_ptr<pomcpe::SessionStore>> store =
      pomcpe::OpenSessionStore(spec, options);
  if (!store.ok()) return store.status();
  if (*store != nullptr) {
    if (absl::StatusOr<pomcpe::SessionStore::Usage> usage = (*store)->Measure(); !usage.ok()) {
      std::cerr << "pomcpe-server: warning: " << usage.status().message()
                << " (calls on sessions fail UNAVAILABLE until the store answers)\n";
    } else {
      std::cerr << "pomcpe-server: session store " << (*store)->name() << ", "
                << usage->records << " sessions\n";
    }
  }
  return std::shared_ptr<pomcpe::SessionStore>(*std::move(store));
}

}  // namespace

int main(int argc, char** argv) {
  pomcpe::SetUsage("serves the pomcpe planning API over gRPC");
  std::vector<char*> rest = absl::ParseCommandLine(argc, argv);
  if (rest.size() > 1) {
    std::cerr << "pomcpe-server: unexpected argument '" << rest[1] << "'\n";
    return 2;
  }
  // Before anything serves: a refused plugin stops the server here.
  if (absl::Status s = pomcpe::LoadDomainPluginsFromFlag(absl::GetFlag(FLAGS_domain_plugins));
      !s.ok()) {
    std::cerr << "pomcpe-server: " << s << "\n";
    return 2;
  }
  pomcpe::ServiceLimits limits;
  limits.sessions.max_sessions = absl::GetFlag(FLAGS_max_sessions);
  limits.sessions.idle_timeout = absl::GetFlag(FLAGS_session_idle_timeout);
  limits.max_nodes_per_session = absl::GetFlag(FLAGS_max_nodes_per_session);
  limits.search_slots = absl::GetFlag(FLAGS_search_slots);
  limits.search_slice = absl::GetFlag(FLAGS_search_slice);
  limits.background_searches = absl::GetFlag(FLAGS_background_searches);
  limits.max_search_threads = absl::GetFlag(FLAGS_max_search_threads);
  limits.max_model_load_time = absl::GetFlag(FLAGS_max_model_load_time);
  if (limits.max_model_load_time <= absl::ZeroDuration()) {
    std::cerr << "pomcpe-server: --max_model_load_time must be positive\n";
    return 2;
  }
  limits.stalled_stream_timeout = absl::GetFlag(FLAGS_stalled_stream_timeout);
  if (limits.stalled_stream_timeout <= absl::ZeroDuration()) {
    std::cerr << "pomcpe-server: --stalled_stream_timeout must be positive\n";
    return 2;
  }
  limits.deadline_margin = absl::GetFlag(FLAGS_deadline_margin);
  if (limits.deadline_margin < absl::ZeroDuration()) {
    std::cerr << "pomcpe-server: --deadline_margin must not be negative\n";
    return 2;
  }
  limits.max_budget = absl::GetFlag(FLAGS_max_budget);
  limits.verbosity = absl::GetFlag(FLAGS_v);
  if (const std::string path = absl::GetFlag(FLAGS_auth_token_file); !path.empty()) {
    std::ifstream in(path);
    if (!(in >> limits.auth_token) || limits.auth_token.size() < 16) {
      std::cerr << "pomcpe-server: --auth_token_file " << path
                << " must hold a token of at least 16 characters\n";
      return 2;
    }
  }
  limits.models.models_dir = absl::GetFlag(FLAGS_models_dir);
  limits.models.max_model_bytes = absl::GetFlag(FLAGS_max_model_bytes);
  if (!limits.models.models_dir.empty() &&
      !std::filesystem::is_directory(limits.models.models_dir)) {
    std::cerr << "pomcpe-server: --models_dir " << limits.models.models_dir
              << " is not a directory\n";
    return 2;
  }
  if (limits.models.max_model_bytes < 1) {
    std::cerr << "pomcpe-server: --max_model_bytes must be positive\n";
    return 2;
  }
  if (limits.sessions.max_sessions < 1 || limits.max_nodes_per_session < 0 ||
      limits.search_slots < -1 ||
      limits.max_budget <= absl::ZeroDuration()) {
    std::cerr << "pomcpe-server: --max_sessions must be >= 1, --max_nodes_per_session >= 0, "
                 "--search_slots >= -1 "
                 "and --max_budget positive\n";
    return 2;
  }
  if (absl::GetFlag(FLAGS_shutdown_grace) < absl::ZeroDuration()) {
    std::cerr << "pomcpe-server: --shutdown_grace must not be negative\n";
    return 2;
  }
  absl::StatusOr<std::shared_ptr<pomcpe::SessionStore>> store = OpenStore(limits);
  if (!store.ok()) {
    std::cerr << "pomcpe-server: " << store.status().message() << "\n";
    return 2;
  }
  limits.store = *std::move(store);
  const std::string address = absl::GetFlag(FLAGS_address);
  pomcpe::TlsFiles tls;
  tls.cert = absl::GetFlag(FLAGS_tls_cert);
  tls.key = absl::GetFlag(FLAGS_tls_key);
  tls.client_ca = absl::GetFlag(FLAGS_tls_client_ca);
  const std::string metrics_address = absl::GetFlag(FLAGS_metrics_address);
  if (!metrics_address.empty()) {
    limits.metrics = std::make_shared<pomcpe::ServerMetrics>();
    if (limits.store != nullptr) {
      limits.store = std::make_shared<pomcpe::MeteredStore>(limits.store, limits.metrics);
    }
  }
  auto running = pomcpe::StartServer(address, limits, absl::GetFlag(FLAGS_threads), tls);
  if (!running.ok()) {
    std::cerr << "pomcpe-server: " << running.status() << "\n";
    return 1;
  }
  const std::string host = address.substr(0, address.rfind(':'));
  std::cout << "listening on " << host << ":" << running->port << std::endl;
  absl::StatusOr<pomcpe::MetricsEndpoint> metrics;
  if (limits.metrics != nullptr) {
    metrics = pomcpe::ServeMetrics(metrics_address, limits.metrics);
    if (!metrics.ok()) {
      std::cerr << "pomcpe-server: " << metrics.status().message() << "\n";
      return 1;
    }
    std::cout << "metrics on http://" << metrics_address.substr(0, metrics_address.rfind(':'))
              << ":" << metrics->port << "/metrics" << std::endl;
  }
  if (!tls.cert.empty()) {
    std::cerr << "pomcpe-server: TLS only" << (tls.client_ca.empty() ? "" : ", client certificates required")
              << "\n";
  }

  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  while (g_signal == 0) absl::SleepFor(absl::Milliseconds(50));
  std::cerr << "pomcpe-server: signal " << g_signal << ", shutting down\n";
  // gRPC's Shutdown takes no new call from here on (a health check is one
  // too: it fails) and lets the calls in flight finish for the grace, then
  // cancels them: their clients see UNAVAILABLE and retry elsewhere (a Plan
  // polls its cancellation every few simulations, so it stops within
  // milliseconds).
  running->server->Shutdown(std::chrono::system_clock::now() +
                            absl::ToChronoMilliseconds(absl::GetFlag(FLAGS_shutdown_grace)));
  running->server->Wait();
  return 0;
}
