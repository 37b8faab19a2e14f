// Copyright 2026 The pomcpe Authors.
//
// Hostile clients, memory: small requests that ask for large allocations.
// Each is refused with the limit it meets and its value before the memory
// is taken, quickly, and logged; the server (under an address-space cap)
// stays up and its peak memory bounded.

#include <chrono>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/hostile/hostile_server.h"

namespace pomcpe {
namespace hostile {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct Bomb {
  const char* name;
  std::string text;
  const char* refusal;  // in the message
};

// Each a few hundred bytes at most; the server takes 1 MiB texts, so its
// models may have 131 072 rows and 524 288 entries, compiled rewards or
// numbers of R (PomdpLimits::ForModelBytes).
std::vector<Bomb> Bombs() {
  return {
      {"rewards by observation for every transition of a wide row (3.9 GB)",
       Preamble(30000, 1, 16384) +
           "T: 0 : * : 0 1.0\nT: 0 : 0 uniform\nO: * : * : 0 1.0\nR: 0 : 0 : * : 0 1.0\n",
       "limit of 524288 compiled rewards"},
      {"rewards by observation through a matrix-shaped R over every state",
       Preamble(2000, 1, 400) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\nR: * : * : * : 3 2.0\n",
       "limit of 524288 compiled rewards"},
      {"1.6 million rows declared", Preamble(100000, 16, 2) + "T: * identity\n",
       "1600000 rows of T, more than the limit of 131072"},
      {"two million states", Preamble(2000000, 1, 2), "must be in [1, 131072], got 2000000"},
      {"a uniform T over 20 000 states (400 million entries)",
       Preamble(20000, 1, 2) + "T: * uniform\nO: * uniform\n",
       "T would hold more than 524288 non-zero probabilities (the limit)"},
      {"a uniform O over 16 384 observations",
       Preamble(100, 1, 16384) + "T: * identity\nO: * uniform\n",
       "O would hold more than 524288 non-zero probabilities (the limit)"},
      {"ten billion zero writes", Preamble(100000, 1, 2) + "T: * : * : * 0.0\n",
       "matrix-entry writes (the limit)"},
  };
}

TEST(HostileMemory, ModelTextsThatExpandBeyondTheLimitsAreRefusedBeforeTheMemoryIsTaken) {
  HostileServer server;
  server.Start({"--max_model_bytes=1048576", "--v=1"});
  const Memory start = server.memory();
  for (const Bomb& bomb : Bombs()) {
    SCOPED_TRACE(bomb.name);
    ASSERT_LT(bomb.text.size(), 300u);
    v1::Session session;
    const auto began = std::chrono::steady_clock::now();
    const grpc::Status status =
        server.stub().CreateSession(server.Context().get(), InlineModel(bomb.text), &session);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(bomb.refusal));
    EXPECT_LT(seconds, kSanitized ? 10.0 : 2.0);
    ASSERT_TRUE(server.Answers()) << server.Log();
  }
  // The worst of them took the limit's own tens of MB, not gigabytes.
  const Memory end = server.memory();
  EXPECT_LT(end.peak_kib - start.peak_kib, 200 * 1024);
  // Each refusal is in the log with its code (3: INVALID_ARGUMENT).
  const std::string log = server.Log();
  size_t refused = 0;
  for (size_t at = log.find("method=CreateSession session=- code=3"); at != std::string::npos;
       at = log.find("method=CreateSession session=- code=3", at + 1)) {
    ++refused;
  }
  EXPECT_EQ(refused, Bombs().size());
}

TEST(HostileMemory, AModelAtTheLimitsLoadsAndGivesItsScratchBack) {
  HostileServer server;
  server.Start({"--max_model_bytes=1048576"});
  // 65 536 states x 2 actions = 131 072 rows, the most a 1 MiB text may have.
  const std::string text = Preamble(65536, 2, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n";
  const Memory before = server.memory();
  const v1::Session session = server.Create(InlineModel(text));
  ASSERT_FALSE(session.session_id().empty());
  const Memory after = server.memory();
  EXPECT_LT(after.peak_kib - before.peak_kib, 200 * 1024);
  // What stays is the model (about 40 bytes a row) and its planner. (A
  // sanitizer's allocator keeps freed memory in quarantine.)
  if (!kSanitized) {
    EXPECT_LT(after.rss_kib - before.rss_kib, 64 * 1024);
  }
  // One row more is refused.
  v1::Session refused;
  const grpc::Status status = server.stub().CreateSession(
      server.Context().get(),
      InlineModel(Preamble(65537, 2, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n"), &refused);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("131074 rows of T, more than the limit of 131072"));
  // Logged without --v: refusals at a limit always are.
  EXPECT_THAT(server.Log(), HasSubstr("method=CreateSession session=- code=3"));
  EXPECT_THAT(server.Log(), Not(HasSubstr("code=0")));
}

TEST(HostileMemory, PlannerRequestsBeyondTheServersLimitsAreRefusedByName) {
  HostileServer server;
  server.Start({"--max_nodes_per_session=50000"});
  v1::CreateSessionRequest request;
  request.set_domain("tiger");
  request.mutable_planner()->set_particles(1000001);
  v1::Session session;
  grpc::Status status = server.stub().CreateSession(server.Context().get(), request, &session);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("1000000"));
  // At the node limit a long Plan keeps answering without growing the tree.
  request.mutable_planner()->set_particles(100000);
  const v1::Session big = server.Create(request);
  const Memory before = server.memory();
  v1::PlanRequest plan;
  plan.set_session_id(big.session_id());
  plan.set_max_simulations(200000);
  v1::PlanResponse response;
  status = server.stub().Plan(server.Context().get(), plan, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(response.tree_full());
  EXPECT_LE(response.nodes(), 50000);
  EXPECT_LT(server.memory().peak_kib - before.peak_kib, 100 * 1024);
  EXPECT_TRUE(server.Answers());
}

}  // namespace
}  // namespace hostile
}  // namespace pomcpe
