// Copyright 2026 The pomcpe Authors.
//
// libFuzzer target for the whole service surface, from request bytes to the
// handlers and back through a real gRPC server (in-process channel). An
// input is a sequence of calls, each [op][length, 2 bytes][request bytes]:
// op's low 4 bits pick the method, bit 4 points the request at one of the
// sessions this input created (bits 5-6 pick which), bit 7 sends it without
// their tokens; the bytes are the request's protobuf encoding. After every
// call: no UNKNOWN or INTERNAL (an exception or a bug behind the handler),
// no error message longer than 2 KiB (client text is quoted short), no call
// past its bounds (every budget here is at most 20 ms, every model load
// 200 ms: a DEADLINE_EXCEEDED at the 3 s deadline is a hang), and a Plan's
// answer is an action of the model with finite statistics.
//
// POMCPE_SERVICE_SEEDS=DIR service_fuzzer writes seed inputs to DIR and
// exits (tests/fuzz/corpus/service holds them).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "google/protobuf/stubs/logging.h"
#include "google/protobuf/util/time_util.h"
#include "grpcpp/grpcpp.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"
#include "server/server.h"

namespace {

namespace v1 = ::pomcpe::v1;
using google::protobuf::util::TimeUtil;

void Check(bool ok, const char* what, const grpc::Status& status = grpc::Status::OK) {
  if (!ok) {
    std::fprintf(stderr, "invariant failed: %s (code %d: %.300s)\n", what, status.error_code(),
                 status.error_message().c_str());
    std::abort();
  }
}

enum Method : uint8_t {
  kListDomains,
  kDescribeDomain,
  kCreateSession,
  kPlan,
  kPlanStream,
  kAdvance,
  kGetBelief,
  kDeleteSession,
  kListSessions,
  kGetTree,
  kMethods
};

struct Harness {
  pomcpe::RunningServer server;
  std::unique_ptr<v1::Planner::Stub> stub;

  Harness() {
    pomcpe::ServiceLimits limits;
    limits.sessions.max_sessions = 8;
    limits.max_budget = absl::Milliseconds(20);
    limits.max_simulations = 2000;
    limits.max_particles = 2000;
    limits.max_nodes_per_session = 20000;
    limits.models.max_model_bytes = 16 << 10;
    limits.max_model_load_time = absl::Milliseconds(200);
    limits.stalled_stream_timeout = absl::Milliseconds(500);
    absl::StatusOr<pomcpe::RunningServer> running = pomcpe::StartServer("127.0.0.1:0", limits);
    if (!running.ok()) {
      std::fprintf(stderr, "cannot start the server: %s\n", running.status().ToString().c_str());
      std::abort();
    }
    server = *std::move(running);
    stub = v1::Planner::NewStub(server.server->InProcessChannel(grpc::ChannelArguments()));
  }
};

struct Created {
  std::string id;
  std::string token;
};

// A request the server cannot parse (a string field that is not UTF-8,
// which the client library sends anyway) is refused by gRPC as INTERNAL
// before any handler sees it.
bool Parses(const google::protobuf::Message& request) {
  std::unique_ptr<google::protobuf::Message> copy(request.New());
  return copy->ParseFromString(request.SerializeAsString());
}

void CheckStatus(const grpc::Status& status, bool parses) {
  Check(status.error_code() != grpc::StatusCode::UNKNOWN, "no UNKNOWN", status);
  Check(status.error_code() != grpc::StatusCode::INTERNAL || !parses,
        "no INTERNAL for a request that parses", status);
  Check(status.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED, "no call past its bounds",
        status);
  Check(status.error_message().size() <= 2048, "error messages stay short", status);
}

void CheckPlan(const v1::PlanResponse& r) {
  Check(r.best_action() >= -1, "best_action is an action or -1");
  for (const v1::ActionStatistics& a : r.actions()) {
    Check(std::isfinite(a.q()) && std::isfinite(a.dh()) && std::isfinite(a.max_dh()),
          "finite action statistics");
    Check(a.visits() >= 0, "visits >= 0");
  }
}

// What does not parse is sent as far as it parsed: still a request.
// *parses says whether the server can parse what is sent.
template <typename Request>
Request Parse(const std::string& bytes, bool* parses) {
  Request request;
  request.ParsePartialFromString(bytes);
  *parses = Parses(request);
  return request;
}

void Call(Harness& h, uint8_t op, const std::string& bytes, std::vector<Created>& created) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(3));
  const Created* target = nullptr;
  if ((op & 0x10) && !created.empty()) target = &created[((op >> 5) & 3) % created.size()];
  if (!(op & 0x80)) {
    for (const Created& c : created) context.AddMetadata("pomcpe-session-token", c.token);
  }
  grpc::Status status;
  bool parses = true;
  switch (static_cast<Method>((op & 0x0f) % kMethods)) {
    case kListDomains: {
      v1::ListDomainsResponse r;
      status = h.stub->ListDomains(&context, Parse<v1::ListDomainsRequest>(bytes, &parses), &r);
      break;
    }
    case kDescribeDomain: {
      v1::DomainDescription r;
      status = h.stub->DescribeDomain(&context, Parse<v1::DescribeDomainRequest>(bytes, &parses), &r);
      break;
    }
    case kCreateSession: {
      v1::Session r;
      status = h.stub->CreateSession(&context, Parse<v1::CreateSessionRequest>(bytes, &parses), &r);
      if (status.ok()) created.push_back({r.session_id(), r.session_token()});
      break;
    }
    case kPlan: {
      auto request = Parse<v1::PlanRequest>(bytes, &parses);
      if (target != nullptr) request.set_session_id(target->id);
      parses = Parses(request);
      v1::PlanResponse r;
      status = h.stub->Plan(&context, request, &r);
      if (status.ok()) CheckPlan(r);
      break;
    }
    case kPlanStream: {
      auto request = Parse<v1::PlanStreamRequest>(bytes, &parses);
      if (target != nullptr) request.mutable_plan()->set_session_id(target->id);
      parses = Parses(request);
      auto reader = h.stub->PlanStream(&context, request);
      v1::PlanResponse r;
      while (reader->Read(&r)) CheckPlan(r);
      status = reader->Finish();
      break;
    }
    case kAdvance: {
      auto request = Parse<v1::AdvanceRequest>(bytes, &parses);
      if (target != nullptr) request.set_session_id(target->id);
      parses = Parses(request);
      v1::AdvanceResponse r;
      status = h.stub->Advance(&context, request, &r);
      break;
    }
    case kGetBelief: {
      auto request = Parse<v1::GetBeliefRequest>(bytes, &parses);
      if (target != nullptr) request.set_session_id(target->id);
      parses = Parses(request);
      v1::Belief r;
      status = h.stub->GetBelief(&context, request, &r);
      break;
    }
    case kDeleteSession: {
      auto request = Parse<v1::DeleteSessionRequest>(bytes, &parses);
      if (target != nullptr) request.set_session_id(target->id);
      parses = Parses(request);
      v1::DeleteSessionResponse r;
      status = h.stub->DeleteSession(&context, request, &r);
      break;
    }
    case kGetTree: {
      auto request = Parse<v1::GetTreeRequest>(bytes, &parses);
      if (target != nullptr) request.set_session_id(target->id);
      parses = Parses(request);
      v1::Tree r;
      status = h.stub->GetTree(&context, request, &r);
      if (status.ok()) {
        Check(r.nodes_size() >= 1 && r.nodes_size() <= 10000, "a tree of 1 to 10000 nodes");
        for (const v1::TreeNode& n : r.nodes()) {
          Check(n.parent() < n.id(), "parents come first");
          Check(std::isfinite(n.q()) && std::isfinite(n.entropy_term()), "finite tree statistics");
        }
      }
      break;
    }
    case kListSessions:
    case kMethods: {
      v1::ListSessionsResponse r;
      status = h.stub->ListSessions(&context, Parse<v1::ListSessionsRequest>(bytes, &parses), &r);
      break;
    }
  }
  CheckStatus(status, parses);
}

void Append(std::string* input, uint8_t op, const google::protobuf::Message& request) {
  const std::string bytes = request.SerializeAsString();
  input->push_back(static_cast<char>(op));
  input->push_back(static_cast<char>(bytes.size() & 0xff));
  input->push_back(static_cast<char>(bytes.size() >> 8));
  *input += bytes;
}

// A few sequences that reach every handler with valid requests.
void WriteSeeds(const std::string& dir) {
  std::vector<std::string> seeds;
  // RockSample(5,6) has 1 601 states, over leaf_value=auto's limit: its
  // sessions roll out, so its inputs do not build a belief bound per
  // session under the sanitizers (tiger, long_hallway and the file fuzz
  // the bound's paths).
  const char* domains[][2] = {{"tiger", ""},
                              {"rocksample", "n=5,k=6"},
                              {"long_hallway", "k1=1,k2=1"},
                              {"pomdp_file", ""}};
  for (const auto& [domain, params] : domains) {
    std::string input;
    v1::CreateSessionRequest create;
    create.set_domain(domain);
    create.set_params(params);
    if (std::string(domain) == "pomdp_file") {
      create.set_model_text(
          "discount: 0.95\nvalues: reward\nstates: 2\nactions: 2\nobservations: 2\n"
          "T: * identity\nO: * : * : 0 0.85\nO: * : * : 1 0.15\nR: 1 : 0 : * : * 10\n");
    }
    create.mutable_planner()->set_particles(200);
    Append(&input, kCreateSession, create);
    v1::PlanRequest plan;
    plan.set_max_simulations(300);
    Append(&input, kPlan | 0x10, plan);
    v1::PlanStreamRequest stream;
    *stream.mutable_plan()->mutable_time_budget() = TimeUtil::MillisecondsToDuration(5);
    *stream.mutable_report_interval() = TimeUtil::MillisecondsToDuration(1);
    Append(&input, kPlanStream | 0x10, stream);
    v1::AdvanceRequest advance;
    advance.set_action_index(0);
    advance.set_observation_index(0);
    advance.set_step(0);
    Append(&input, kAdvance | 0x10, advance);
    Append(&input, kGetBelief | 0x10, v1::GetBeliefRequest());
    Append(&input, kGetTree | 0x10, v1::GetTreeRequest());
    Append(&input, kListSessions, v1::ListSessionsRequest());
    v1::DescribeDomainRequest describe;
    describe.set_domain(domain);
    describe.set_params(params);
    Append(&input, kDescribeDomain, describe);
    Append(&input, kDeleteSession | 0x10, v1::DeleteSessionRequest());
    Append(&input, kListDomains, v1::ListDomainsRequest());
    seeds.push_back(input);
  }
  for (size_t i = 0; i < seeds.size(); ++i) {
    std::ofstream(dir + "/seed-" + std::to_string(i), std::ios::binary) << seeds[i];
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The client library logs every string that is not UTF-8 it sends.
  google::protobuf::SetLogHandler(nullptr);
  if (const char* dir = std::getenv("POMCPE_SERVICE_SEEDS")) {
    WriteSeeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Harness* harness = new Harness();  // one server for the whole run
  std::vector<Created> created;
  size_t pos = 0;
  for (int calls = 0; pos + 3 <= size && calls < 32; ++calls) {
    const uint8_t op = data[pos];
    const size_t length = std::min<size_t>(data[pos + 1] | (data[pos + 2] << 8), size - pos - 3);
    const std::string bytes(reinterpret_cast<const char*>(data + pos + 3), length);
    pos += 3 + length;
    Call(*harness, op, bytes, created);
  }
  // Every input starts from a server without its sessions.
  for (const Created& c : created) {
    grpc::ClientContext context;
    context.AddMetadata("pomcpe-session-token", c.token);
    v1::DeleteSessionRequest request;
    request.set_session_id(c.id);
    v1::DeleteSessionResponse response;
    harness->stub->DeleteSession(&context, request, &response);
  }
  return 0;
}
