// Copyright 2026 The pomcpe Authors.
//
// pomcpe: the command-line client of pomcpe-server.
//
//   pomcpe domains
//   pomcpe describe DOMAIN [--params=...]
//   pomcpe create DOMAIN [--params=... --algorithm=... --c=... --seed=...]
//   pomcpe create pomdp_file --model_file=tiger.95.pomdp   (the file sent inline)
//   pomcpe create pomdp_file --params=path=tiger.95.pomdp  (under the server's --models_dir)
//   pomcpe plan SESSION [--budget=200ms] [--sims=N] [--stream --interval=50ms]
//   pomcpe advance SESSION ACTION OBSERVATION     (names, or numbers as indices)
//   pomcpe advance SESSION ACTION --observation_values=V1,V2,...  (vector observations)
//   pomcpe belief SESSION [--top_k=10]
//   pomcpe tree SESSION [--depth=2 --min_visits=N --max_nodes=200 --format=text|json|dot]
//   pomcpe sessions SESSION...                    (a server lists only the sessions named)
//   pomcpe delete SESSION
//   pomcpe health
//   pomcpe run --domain=long_hallway --params=k1=1,k2=1 --episodes=100 --parallel=4
//   pomcpe run --model_file=models/tiger.95.pomdp --max_steps=90
//
// SESSION is the handle ID:TOKEN that `create` prints: the token proves the
// session is the caller's. --auth_token_file for a server that wants one.
// Output is for people by default and JSON with --json (protobuf's JSON of
// the response; for `run`, the same keys as pomcpe-experiment --json).
// Errors print the status code and message and exit 1; usage errors exit 2.


#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/time/time.h"
#include "pomcpe/client/connection.h"
#include "client/remote_planner.h"
#include "domains/plugins.h"
#include "domains/registry.h"
#include "experiment/progress.h"
#include "experiment/run_flags.h"
#include "experiment/runner.h"
#include "port/model_fault.h"
#include "port/mutex.h"
#include "port/quote.h"
#include "port/usage.h"
#include "google/protobuf/util/json_util.h"
#include "google/protobuf/util/time_util.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "server/planner_config.h"
#include "view/tree_format.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "host:port of pomcpe-server");
ABSL_FLAG(bool, json, false, "print JSON instead of text");
ABSL_FLAG(std::string, auth_token_file, "",
          "file holding the server's auth token, sent as 'authorization: Bearer' on every call");
ABSL_FLAG(std::string, tls_ca, "",
          "PEM CA certificates to verify a TLS server with (empty: plaintext)");
ABSL_FLAG(std::string, tls_cert, "", "with --tls_ca: PEM client certificate (mutual TLS)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert");
ABSL_FLAG(absl::Duration, budget, absl::Milliseconds(200), "plan: time budget");
ABSL_FLAG(int64_t, sims, 0, "plan: simulation budget (0: time only)");
ABSL_FLAG(bool, stream, false, "plan: stream the anytime best action");
ABSL_FLAG(absl::Duration, interval, absl::Milliseconds(50), "plan --stream: report interval");
ABSL_FLAG(int, top_k, 10, "belief: states to list");
ABSL_FLAG(int, depth, 2, "tree: action levels below the root to show");
ABSL_FLAG(int64_t, min_visits, 0, "tree: leave out nodes with fewer visits");
ABSL_FLAG(int, max_nodes, 200, "tree: show at most this many nodes (the server allows 10000)");
ABSL_FLAG(std::string, format, "text", "tree: text (an outline), json, or dot (Graphviz)");
ABSL_FLAG(std::string, model_file, "",
          "describe/create/run: a local .pomdp file, sent to the server inline (domain "
          "pomdp_file); run also simulates the world with it");
ABSL_FLAG(int, parallel, 2, "run: episodes played at once (one session each)");
ABSL_FLAG(absl::Duration, timeout, absl::Seconds(120), "deadline of each call");
ABSL_FLAG(bool, wait_for_server, false,
          "wait (up to --timeout) for an unreachable server instead of failing at once, "
          "e.g. when started beside it by compose");
ABSL_FLAG(absl::Duration, retry_for, absl::Seconds(30),
          "retry calls that fail UNAVAILABLE (a replica that died, a store briefly away, "
          "a Redis Sentinel failover) for this long, with backoff (0: never)");
ABSL_FLAG(std::string, observation_values, "",
          "advance: the observation of a domain with vector observations (describe says how "
          "many values), comma-separated, e.g. --observation_values=9.93 or =1.5,-2");
ABSL_FLAG(int, step, -1,
          "advance: the step the session is at (default: asked of the server first), so "
          "that a retried Advance is never applied twice");
ABSL_FLAG(bool, keep_sessions, false,
          "run: leave each episode's session on the server instead of deleting it");
ABSL_FLAG(std::string, history_out, "",
          "run: write each episode's session id and its steps (action:observation ...) to "
          "this file, one line per episode");

namespace {

namespace v1 = ::pomcpe::v1;
using google::protobuf::util::TimeUtil;

int Usage(const std::string& message) {
  std::cerr << "pomcpe: " << message << "\n(see pomcpe --help)\n";
  return 2;
}

int Fail(const grpc::Status& status) {
  std::cerr << "error: " << absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code()))
            << ": " << status.error_message() << "\n";
  return 1;
}

int Fail(const absl::Status& status) {
  std::cerr << "error: " << absl::StatusCodeToString(status.code()) << ": " << status.message()
            << "\n";
  return 1;
}

std::string Json(const google::protobuf::Message& m) { return pomcpe::ToJson(m); }

using pomcpe::Connection;
using pomcpe::SessionHandle;

std::string IdOf(const std::string& handle) { return SessionHandle::Parse(handle).id; }
std::vector<std::string> TokenOf(const std::string& handle) {
  return {SessionHandle::Parse(handle).token};
}

// The connection the flags describe; exits when a file they name cannot be
// read (a client without its certificates or token cannot do anything).
std::unique_ptr<Connection> ConnectOrDie() {
  pomcpe::ConnectionOptions options;
  options.address = absl::GetFlag(FLAGS_server);
  options.tls_ca = absl::GetFlag(FLAGS_tls_ca);
  options.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  options.tls_key = absl::GetFlag(FLAGS_tls_key);
  options.timeout = absl::GetFlag(FLAGS_timeout);
  options.wait_for_server = absl::GetFlag(FLAGS_wait_for_server);
  options.retry_for = absl::GetFlag(FLAGS_retry_for);
  if (const std::string path = absl::GetFlag(FLAGS_auth_token_file); !path.empty()) {
    std::ifstream in(path);
    if (!(in >> options.auth_token)) {
      std::cerr << "pomcpe: --auth_token_file: cannot read a token from " << path << "\n";
      std::exit(2);
    }
  }
  absl::StatusOr<std::unique_ptr<Connection>> connection = Connection::Open(options);
  if (!connection.ok()) {
    std::cerr << "pomcpe: " << connection.status().message() << "\n";
    std::exit(2);
  }
  return *std::move(connection);
}

void PrintPlan(const v1::PlanResponse& r) {
  // A search that waited for a core says how long it had one.
  const std::string searched =
      TimeUtil::DurationToMicroseconds(r.search_time()) <
              TimeUtil::DurationToMicroseconds(r.elapsed()) * 9 / 10
          ? absl::StrCat(" (", TimeUtil::ToString(r.search_time()), " on a core)")
          : "";
  std::cout << absl::StrFormat(
      "best action: %s (%d)   %d simulations in %s%s, %d nodes, depth %d%s\n",
      r.best_action_name(), r.best_action(), r.simulations(), TimeUtil::ToString(r.elapsed()),
      searched, r.nodes(), r.max_depth(), r.stopped_early() ? " (stopped early)" : "");
  std::cout << absl::StrFormat("  %-16s %10s %12s %10s %10s\n", "action", "visits", "Q", "DH",
                               "maxDH");
  for (const v1::ActionStatistics& a : r.actions()) {
    std::cout << absl::StrFormat("  %-16s %10d %12.4f %10.4f %10.4f\n", a.name(), a.visits(),
                                 a.q(), a.dh(), a.max_dh());
  }
}

void PrintBelief(const v1::Belief& b) {
  std::cout << absl::StrFormat("entropy %.6f nats, %d particles, %d distinct states\n",
                               b.entropy(), b.particles(), b.distinct_states());
  for (const v1::BeliefState& s : b.top()) {
    std::cout << absl::StrFormat("  %8.4f  %s\n", s.probability(), s.name());
  }
}

int Domains(Connection& client) {
  v1::ListDomainsResponse r;
  grpc::Status s = client.api().ListDomains(client.Context().get(), {}, &r);
  if (!s.ok()) return Fail(s);
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << Json(r) << "\n";
    return 0;
  }
  for (const v1::DomainInfo& d : r.domains()) {
    std::cout << d.name() << ": " << d.description() << "\n";
    for (const v1::DomainParameter& p : d.parameters()) {
      std::cout << absl::StrFormat("    %-10s default %-6s %s\n", p.name(), p.default_value(),
                                   p.description());
    }
  }
  return 0;
}

// The --model_file's text ("" without the flag), and the domain it implies.
absl::StatusOr<std::string> ModelText(std::string* domain) {
  const std::string path = absl::GetFlag(FLAGS_model_file);
  if (path.empty()) return std::string();
  if (!domain->empty() && *domain != "pomdp_file") {
    return absl::InvalidArgumentError(absl::StrCat(
        "--model_file is a .pomdp file, for domain pomdp_file, not '", *domain, "'"));
  }
  *domain = "pomdp_file";
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read --model_file ", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int Describe(Connection& client, std::string domain) {
  absl::StatusOr<std::string> text = ModelText(&domain);
  if (!text.ok()) return Fail(text.status());
  v1::DescribeDomainRequest request;
  request.set_domain(domain);
  request.set_params(absl::GetFlag(FLAGS_params));
  request.set_model_text(*text);
  v1::DomainDescription r;
  grpc::Status s = client.api().DescribeDomain(client.Context().get(), request, &r);
  if (!s.ok()) return Fail(s);
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << Json(r) << "\n";
    return 0;
  }
  std::cout << absl::StrFormat("%s%s%s: %d states, discount %g, rewards in [%g, %g]%s\n",
                               r.domain(), r.params().empty() ? "" : " ", r.params(),
                               r.num_states(), r.discount(),
                               r.min_reward(), r.max_reward(),
                               r.episodic() ? ", has terminal states" : "");
  std::cout << "actions: " << absl::StrJoin(r.action_names(), ", ") << "\n";
  if (r.observation_dimensions() > 0) {
    std::cout << "observations: vectors of " << r.observation_dimensions()
              << " values (advance SESSION ACTION --observation_values=V1,...)\n";
  } else if (r.observation_names_size() == r.num_observations()) {
    std::cout << "observations: " << absl::StrJoin(r.observation_names(), ", ") << "\n";
  } else {
    std::cout << "observations: " << r.num_observations() << " (too many to list)\n";
  }
  if (r.state_names_size() > 0 && r.state_names_size() <= 100) {
    std::cout << "states: " << absl::StrJoin(r.state_names(), ", ") << "\n";
  }
  return 0;
}

int Create(Connection& client, std::string domain) {
  absl::StatusOr<pomcpe::ExperimentConfig> config = pomcpe::ExperimentConfigFromFlags();
  if (!config.ok()) return Fail(config.status());
  absl::StatusOr<std::string> text = ModelText(&domain);
  if (!text.ok()) return Fail(text.status());
  v1::CreateSessionRequest request;
  request.set_domain(domain);
  request.set_params(absl::GetFlag(FLAGS_params));
  request.set_model_text(*text);
  config->planner.seed = absl::GetFlag(FLAGS_seed);
  *request.mutable_planner() = pomcpe::ConfigFromOptions(config->planner, config->variant);
  v1::Session r;
  grpc::Status s = client.api().CreateSession(client.Context().get(), request, &r);
  if (!s.ok()) return Fail(s);
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << Json(r) << "\n";
  } else {
    std::cout << SessionHandle::Of(r).ToString() << "\n";
  }
  return 0;
}

v1::PlanRequest MakePlanRequest(const std::string& session) {
  v1::PlanRequest request;
  request.set_session_id(IdOf(session));
  *request.mutable_time_budget() =
      TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(absl::GetFlag(FLAGS_budget)));
  request.set_max_simulations(absl::GetFlag(FLAGS_sims));
  return request;
}

int Plan(Connection& client, const std::string& session) {
  const bool json = absl::GetFlag(FLAGS_json);
  if (absl::GetFlag(FLAGS_stream)) {
    v1::PlanStreamRequest request;
    *request.mutable_plan() = MakePlanRequest(session);
    *request.mutable_report_interval() =
        TimeUtil::NanosecondsToDuration(absl::ToInt64Nanoseconds(absl::GetFlag(FLAGS_interval)));
    auto context = client.Context(TokenOf(session));
    auto reader = client.api().PlanStream(context.get(), request);
    v1::PlanResponse r;
    while (reader->Read(&r)) {
      if (json) {
        std::cout << Json(r) << "\n";
      } else if (r.final()) {
        PrintPlan(r);
      } else {
        std::cout << absl::StrFormat("  ... %s after %d simulations\n", r.best_action_name(),
                                     r.simulations());
      }
    }
    grpc::Status s = reader->Finish();
    return s.ok() ? 0 : Fail(s);
  }
  v1::PlanResponse r;
  const v1::PlanRequest request = MakePlanRequest(session);
  grpc::Status s = client.Retry(TokenOf(session), [&](grpc::ClientContext* context) {
    return client.api().Plan(context, request, &r);
  });
  if (!s.ok()) return Fail(s);
  if (json) {
    std::cout << Json(r) << "\n";
  } else {
    PrintPlan(r);
  }
  return 0;
}

int Advance(Connection& client, const std::vector<std::string>& args) {
  const std::string& session = args[0];
  const std::string& action = args[1];
  const std::string values = absl::GetFlag(FLAGS_observation_values);
  if (args.size() == 3 && !values.empty()) {
    return Usage("advance takes the observation as OBSERVATION or --observation_values, not both");
  }
  if (args.size() == 2 && values.empty()) {
    return Usage("advance needs the observation: OBSERVATION (a name or an index), or "
                 "--observation_values=V1,V2,... for a domain with vector observations");
  }
  v1::AdvanceRequest request;
  request.set_session_id(IdOf(session));
  int index = 0;
  if (absl::SimpleAtoi(action, &index)) {
    request.set_action_index(index);
  } else {
    request.set_action_name(action);
  }
  if (!values.empty()) {
    for (absl::string_view v : absl::StrSplit(values, ',')) {
      double value = 0;
      if (!absl::SimpleAtod(absl::StripAsciiWhitespace(v), &value) || !std::isfinite(value)) {
        return Usage(absl::StrCat("--observation_values: ", pomcpe::Quote(v),
                                  " is not a finite number"));
      }
      request.mutable_observation_values()->add_values(value);
    }
  } else if (absl::SimpleAtoi(args[2], &index)) {
    request.set_observation_index(index);
  } else {
    request.set_observation_name(args[2]);
  }
  int step = absl::GetFlag(FLAGS_step);
  if (step < 0) {
    // The step makes a retry safe; ask the server where the session is.
    v1::ListSessionsResponse listed;
    grpc::Status s = client.Retry(TokenOf(session), [&](grpc::ClientContext* context) {
      return client.api().ListSessions(context, {}, &listed);
    });
    if (!s.ok()) return Fail(s);
    for (const v1::SessionSummary& x : listed.sessions()) {
      if (x.session_id() == request.session_id()) step = x.steps();
    }
    if (step < 0) return Fail(grpc::Status(grpc::StatusCode::NOT_FOUND, "no such session"));
  }
  request.set_step(step);
  v1::AdvanceResponse r;
  grpc::Status s = client.Retry(TokenOf(session), [&](grpc::ClientContext* context) {
    return client.api().Advance(context, request, &r);
  });
  if (!s.ok()) return Fail(s);
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << Json(r) << "\n";
    return 0;
  }
  std::cout << "step " << r.steps() << (r.terminal() ? " (episode ended)" : "") << "\n";
  PrintBelief(r.belief());
  return 0;
}

int Belief(Connection& client, const std::string& session) {
  v1::GetBeliefRequest request;
  request.set_session_id(IdOf(session));
  request.set_top_k(absl::GetFlag(FLAGS_top_k));
  v1::Belief r;
  grpc::Status s = client.Retry(TokenOf(session), [&](grpc::ClientContext* context) {
    return client.api().GetBelief(context, request, &r);
  });
  if (!s.ok()) return Fail(s);
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << Json(r) << "\n";
  } else {
    PrintBelief(r);
  }
  return 0;
}

int Tree(Connection& client, const std::string& session) {
  const std::string format = absl::GetFlag(FLAGS_format);
  if (format != "text" && format != "json" && format != "dot") {
    return Usage(absl::StrCat("--format must be text, json or dot, got '", format, "'"));
  }
  v1::GetTreeRequest request;
  request.set_session_id(IdOf(session));
  request.set_max_depth(absl::GetFlag(FLAGS_depth));
  request.set_min_visits(absl::GetFlag(FLAGS_min_visits));
  request.set_max_nodes(absl::GetFlag(FLAGS_max_nodes));
  v1::Tree r;
  grpc::Status s = client.Retry(TokenOf(session), [&](grpc::ClientContext* context) {
    return client.api().GetTree(context, request, &r);
  });
  if (!s.ok()) return Fail(s);
  if (format == "json" || absl::GetFlag(FLAGS_json)) {
    std::cout << Json(r) << "\n";
  } else if (format == "dot") {
    std::cout << pomcpe::TreeDot(r);
  } else {
    std::cout << pomcpe::TreeText(r);
  }
  return 0;
}

// Lists the sessions whose handles are given (a server shows a caller only
// the sessions whose tokens it sends).
int Sessions(Connection& client, const std::vector<std::string>& handles) {
  std::vector<std::string> tokens;
  for (const std::string& h : handles) {
    for (const std::string& t : TokenOf(h)) tokens.push_back(t);
  }
  v1::ListSessionsResponse r;
  grpc::Status s = client.api().ListSessions(client.Context(tokens).get(), {}, &r);
  if (!s.ok()) return Fail(s);
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << Json(r) << "\n";
    return 0;
  }
  std::cout << absl::StrFormat("%-32s  %-12s %-18s %6s %9s %s\n", "session", "domain", "params",
                               "steps", "nodes", "idle");
  for (const v1::SessionSummary& x : r.sessions()) {
    std::cout << absl::StrFormat("%-32s  %-12s %-18s %6d %9d %s%s\n", x.session_id(), x.domain(),
                                 x.params().empty() ? "-" : x.params(), x.steps(), x.nodes(),
                                 TimeUtil::ToString(x.idle()), x.terminal() ? " (ended)" : "");
  }
  return 0;
}

int Delete(Connection& client, const std::string& session) {
  v1::DeleteSessionRequest request;
  request.set_session_id(IdOf(session));
  v1::DeleteSessionResponse r;
  grpc::Status s = client.api().DeleteSession(client.Context(TokenOf(session)).get(), request, &r);
  if (!s.ok()) return Fail(s);
  if (!absl::GetFlag(FLAGS_json)) std::cout << "deleted " << session << "\n";
  return 0;
}

int Health(Connection& client) {
  auto health = grpc::health::v1::Health::NewStub(client.channel());
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse r;
  grpc::Status s = health->Check(client.Context().get(), request, &r);
  if (!s.ok()) return Fail(s);
  const bool serving = r.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  std::cout << (serving ? "SERVING" : "NOT_SERVING") << "\n";
  return serving ? 0 : 1;
}

// Whether the server lists `domain` (false too when it cannot be asked).
bool ServerServes(Connection& client, const std::string& domain) {
  v1::ListDomainsResponse listed;
  if (!client.api().ListDomains(client.Context().get(), {}, &listed).ok()) return false;
  for (const v1::DomainInfo& d : listed.domains()) {
    if (d.name() == domain) return true;
  }
  return false;
}

int Run(Connection& client) {
  // `run` plays the world with its own copy of the model: a plugin's domain
  // needs the plugin here as on the server.
  if (absl::Status s = pomcpe::LoadDomainPluginsFromFlag(absl::GetFlag(FLAGS_domain_plugins));
      !s.ok()) {
    return Fail(s);
  }
  absl::StatusOr<pomcpe::ExperimentConfig> made = pomcpe::ExperimentConfigFromFlags();
  if (!made.ok()) return Fail(made.status());
  pomcpe::ExperimentConfig config = *std::move(made);
  if (absl::Status s = pomcpe::ValidateRun(config); !s.ok()) return Fail(s);
  std::string text;
  if (!absl::GetFlag(FLAGS_model_file).empty()) {
    config.domain = "pomdp_file";
    absl::StatusOr<std::string> read = ModelText(&config.domain);
    if (!read.ok()) return Fail(read.status());
    text = *std::move(read);
  } else if (config.domain == "pomdp_file") {
    return Fail(absl::InvalidArgumentError(
        "run plays a .pomdp model given by --model_file=FILE: the client simulates the world "
        "with it and sends its text to the server"));
  }
  // The client simulates the world with its own copy of the domain.
  absl::StatusOr<std::unique_ptr<pomcpe::Model>> model =
      text.empty() ? pomcpe::MakeModel(config.domain, config.params)
                   : pomcpe::MakePomdpModelFromText(config.params, text,
                                                    absl::GetFlag(FLAGS_model_file));
  if (!model.ok()) {
    if (model.status().code() == absl::StatusCode::kNotFound && ServerServes(client, config.domain)) {
      return Fail(absl::NotFoundError(absl::StrCat(
          "the server serves domain ", pomcpe::Quote(config.domain),
          ", but `pomcpe run` simulates the world here with its own copy of the model: load the "
          "same plugin here too (--domain_plugins=PATH or $POMCPE_DOMAIN_PLUGINS)")));
    }
    return Fail(model.status());
  }
  std::unique_ptr<pomcpe::HistoryFile> history;
  if (const std::string path = absl::GetFlag(FLAGS_history_out); !path.empty()) {
    history = std::make_unique<pomcpe::HistoryFile>(path);
    if (!history->ok()) return Usage(absl::StrCat("--history_out: cannot write ", path));
  }
  // The planner as the server resolved it (c, e, the leaf value and the
  // recommendation in force), from the first session's echo: what the
  // summary reports, as pomcpe-experiment's does.
  struct Resolved {
    pomcpe::Mutex mu;
    std::optional<v1::PlannerConfig> planner ABSL_GUARDED_BY(mu);
  } resolved;
  pomcpe::ProgressBar progress("episodes", config.episodes);
  const auto start = std::chrono::steady_clock::now();
  auto results = pomcpe::RunEpisodesInParallel(
      config.episodes, absl::GetFlag(FLAGS_parallel),
      [&](int i) -> absl::StatusOr<pomcpe::EpisodeResult> {
        pomcpe::PlannerOptions options = config.planner;
        options.seed = pomcpe::PlannerSeed(config.seed, i);
        v1::CreateSessionRequest request;
        request.set_domain(config.domain);
        request.set_params(config.params);
        request.set_model_text(text);
        *request.mutable_planner() = pomcpe::ConfigFromOptions(options, config.variant);
        absl::StatusOr<pomcpe::RemoteSession> session = pomcpe::RemoteSession::Create(client, request);
        if (!session.ok()) {
          return absl::Status(session.status().code(),
                              absl::StrCat("CreateSession: ", session.status().message()));
        }
        {
          pomcpe::MutexLock lock(&resolved.mu);
          if (!resolved.planner.has_value()) resolved.planner = session->created().planner();
        }
        pomcpe::RemotePlannerOptions remote_options;
        remote_options.keep_session = absl::GetFlag(FLAGS_keep_sessions);
        remote_options.history = history.get();
        pomcpe::RemotePlanner remote(*std::move(session), config.time_per_step,
                                     config.sims_per_step, remote_options);
        return pomcpe::PlayEpisode(**model, remote, config.max_steps,
                                   pomcpe::WorldSeed(config.seed, i));
      },
      [&](int done, const pomcpe::EpisodeResult& last) { progress.Finished(done, last); });
  // The world here is the CLI's own copy of the model: what it throws
  // is named by its domain, as the server names its own.
  if (!results.ok()) return Fail(pomcpe::NameDomain(results.status(), config.domain));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  {
    pomcpe::MutexLock lock(&resolved.mu);
    if (resolved.planner.has_value()) {
      absl::StatusOr<pomcpe::PlannerOptions> in_force =
          pomcpe::OptionsFromConfig(*resolved.planner, std::numeric_limits<int>::max());
      if (in_force.ok()) config.planner = *in_force;
    }
  }
  v1::ExperimentSummary summary;
  if (absl::Status named = pomcpe::GuardModelCall(
          "the model, asked for the summary's names,",
          [&] { summary = pomcpe::Summarize(config, **model, *results, wall); });
      !named.ok()) {
    return Fail(pomcpe::NameDomain(named, config.domain));
  }
  if (absl::GetFlag(FLAGS_json)) {
    std::cout << pomcpe::ToJson(summary) << "\n";
  } else {
    std::cout << pomcpe::FormatTable({summary});
  }
  return 0;
}

// The subcommands: each one's name, the arguments it takes, and what runs
// it. The usage and the dispatch are made from this table.
using Arguments = std::vector<std::string>;
struct Command {
  const char* name;
  int arguments;       // how many; -1: one or more
  const char* syntax;  // its arguments as the usage shows them
  int (*run)(Connection& client, const Arguments& args);
  int optional = 0;    // how many more it may take
};
constexpr Command kCommands[] = {
    {"domains", 0, "", [](Connection& c, const Arguments&) { return Domains(c); }},
    {"describe", 1, "DOMAIN", [](Connection& c, const Arguments& a) { return Describe(c, a[0]); }},
    {"create", 1, "DOMAIN", [](Connection& c, const Arguments& a) { return Create(c, a[0]); }},
    {"plan", 1, "SESSION", [](Connection& c, const Arguments& a) { return Plan(c, a[0]); }},
    {"advance", 2, "SESSION ACTION [OBSERVATION]",
     [](Connection& c, const Arguments& a) { return Advance(c, a); }, 1},
    {"belief", 1, "SESSION", [](Connection& c, const Arguments& a) { return Belief(c, a[0]); }},
    {"tree", 1, "SESSION", [](Connection& c, const Arguments& a) { return Tree(c, a[0]); }},
    {"sessions", -1, "SESSION...", [](Connection& c, const Arguments& a) { return Sessions(c, a); }},
    {"delete", 1, "SESSION", [](Connection& c, const Arguments& a) { return Delete(c, a[0]); }},
    {"health", 0, "", [](Connection& c, const Arguments&) { return Health(c); }},
    {"run", 0, "(flags only)", [](Connection& c, const Arguments&) { return Run(c); }},
};

std::string UsageText() {
  std::string text = "command-line client of pomcpe-server.\n";
  for (const Command& command : kCommands) {
    absl::StrAppend(&text, "  pomcpe ", command.name, *command.syntax ? " " : "", command.syntax,
                    "\n");
  }
  absl::StrAppend(&text, "flags go anywhere, e.g. pomcpe plan SESSION --budget=100ms --json");
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  pomcpe::SetUsage(UsageText());
  std::vector<char*> args = absl::ParseCommandLine(argc, argv);
  if (args.size() < 2) return Usage("no command given");
  const std::string name = args[1];
  const Arguments rest(args.begin() + 2, args.end());
  for (const Command& command : kCommands) {
    if (name != command.name) continue;
    const bool count_ok =
        command.arguments >= 0
            ? rest.size() >= static_cast<size_t>(command.arguments) &&
                  rest.size() <= static_cast<size_t>(command.arguments + command.optional)
            : !rest.empty();
    if (!count_ok) {
      return Usage(absl::StrCat(name, " takes ",
                                command.arguments == 0 ? "no arguments" : command.syntax,
                                absl::StartsWith(command.syntax, "SESSION")
                                    ? " (the handles ID:TOKEN that `pomcpe create` printed: a "
                                      "server lists and serves only the sessions whose tokens "
                                      "a call carries)"
                                    : ""));
    }
    // A SESSION is a handle ID:TOKEN; an id alone would be refused by the
    // server for want of the token, which says less about what to type.
    if (absl::StartsWith(command.syntax, "SESSION")) {
      const size_t handles = command.arguments < 0 ? rest.size() : 1;
      for (size_t i = 0; i < handles; ++i) {
        if (SessionHandle::Parse(rest[i]).token.empty()) {
          return Usage(absl::StrCat("SESSION is the handle ID:TOKEN that `pomcpe create` "
                                    "printed; ", pomcpe::Quote(rest[i]), " has no token"));
        }
      }
    }
    std::unique_ptr<Connection> connection = ConnectOrDie();
    return command.run(*connection, rest);
  }
  return Usage(absl::StrCat("unknown command '", name, "'"));
}
