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

// Each a few hundred bytes at most. What a model may hold grows with its
// text (PomdpLimits::ForModelBytes of the text's size, at least 65 536
// rows, non-zero entries, compiled rewards or numbers of R), whatever
// --max_model_bytes allows.
std::vector<Bomb> Bombs() {
  return {
      {"100 000 states x 10 actions from one T and one O entry (the issue's 107 bytes)",
       Preamble(100000, 10, 2) + "T: 0 : 0 : 0 1.0\nO: 0 : 0 : 0 1.0\n",
       "the number of states must be in [1, 65536], got 100000"},
      {"rewards by observation for every transition of a wide row (3.9 GB)",
       Preamble(30000, 1, 16384) +
           "T: 0 : * : 0 1.0\nT: 0 : 0 uniform\nO: * : * : 0 1.0\nR: 0 : 0 : * : 0 1.0\n",
       "limit of 65536 compiled rewards"},
      {"rewards by observation through a matrix-shaped R over every state",
       Preamble(2000, 1, 400) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\nR: * : * : * : 3 2.0\n",
       "limit of 65536 compiled rewards"},
      {"1.6 million rows declared", Preamble(100000, 16, 2) + "T: * identity\n",
       "must be in [1, 65536], got 100000"},
      {"more rows than the text's size allows", Preamble(40000, 2, 2) + "T: * identity\n",
       "80000 rows of T, more than the limit of 65536"},
      {"two million states", Preamble(2000000, 1, 2), "must be in [1, 65536], got 2000000"},
      {"a uniform T over 20 000 states (400 million entries)",
       Preamble(20000, 1, 2) + "T: * uniform\nO: * uniform\n",
       "T would hold more than 65536 non-zero probabilities (the limit)"},
      {"a uniform O over 16 384 observations",
       Preamble(100, 1, 16384) + "T: * identity\nO: * uniform\n",
       "O would hold more than 65536 non-zero probabilities (the limit)"},
      {"ten billion zero writes", Preamble(60000, 1, 2) + "T: * : * : * 0.0\n",
       "matrix-entry writes (the limit)"},
  };
}

v1::DescribeDomainRequest DescribeInline(const std::string& text) {
  v1::DescribeDomainRequest request;
  request.set_domain("pomdp_file");
  request.set_model_text(text);
  return request;
}

TEST(HostileMemory, ModelTextsThatExpandBeyondTheirOwnLimitsAreRefusedBeforeTheMemoryIsTaken) {
  HostileServer server;
  // The server takes texts of 8 MiB; these small ones still get small limits.
  server.Start({"--max_model_bytes=8388608", "--v=1"});
  const Memory start = server.memory();
  for (const Bomb& bomb : Bombs()) {
    SCOPED_TRACE(bomb.name);
    ASSERT_LT(bomb.text.size(), 300u);
    const auto began = std::chrono::steady_clock::now();
    v1::DomainDescription description;
    const grpc::Status described = server.stub().DescribeDomain(
        server.Context().get(), DescribeInline(bomb.text), &description);
    v1::Session session;
    const grpc::Status status =
        server.stub().CreateSession(server.Context().get(), InlineModel(bomb.text), &session);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    for (const grpc::Status& s : {described, status}) {
      EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
      EXPECT_THAT(s.error_message(), HasSubstr(bomb.refusal));
      EXPECT_THAT(s.error_message(), HasSubstr("the limits grow with the model's text"));
    }
    EXPECT_LT(seconds, kSanitized ? 20.0 : 4.0);
    ASSERT_TRUE(server.Answers()) << server.Log();
  }
  // The worst of them took the limits' own few MB, not gigabytes.
  const Memory end = server.memory();
  EXPECT_LT(end.peak_kib - start.peak_kib, 128 * 1024);
  // Each refusal is in the log with its code (3: INVALID_ARGUMENT).
  const std::string log = server.Log();
  size_t refused = 0;
  for (size_t at = log.find("session=- code=3"); at != std::string::npos;
       at = log.find("session=- code=3", at + 1)) {
    ++refused;
  }
  EXPECT_EQ(refused, 2 * Bombs().size());
}

// Texts under 1 KiB at the edge of their limits: each is described and
// loaded into a session (its planner and root particles made), and together
// they raise the server's peak memory by less than 128 MiB
// (docs/hardening.md states the bound). A search tree's growth is bounded
// apart, by --max_nodes_per_session.
TEST(HostileMemory, SmallTextsAtTheirLimitsLoadWithinTheStatedMemory) {
  HostileServer server;
  server.Start({"--max_model_bytes=8388608"});
  const std::vector<std::string> texts = {
      // 32 768 states x 2 actions = 65 536 rows: the most a small text may have.
      Preamble(32768, 2, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n",
      // 16 384 actions, each a row of T and O and a name.
      Preamble(2, 16384, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n",
      // 16 384 observations, O uniform over them: 32 768 non-zero entries.
      Preamble(2, 1, 16384) + "T: * : * : 0 1.0\nO: * uniform\n",
      // Rewards that depend on the observation: 64 transitions x 1 000.
      Preamble(8, 1, 1000) + "T: * uniform\nO: * : * : 0 1.0\nR: * : * : * : 3 2.0\n",
      // The MDP rollout's value iteration over 4 096 states x 8 actions.
      Preamble(4096, 8, 2) + "T: * : * : 0 0.5\nT: * : * : 1 0.5\nO: * : * : 0 1.0\n"
                             "R: * : 0 : * : * 1.0\n",
  };
  const Memory before = server.memory();
  for (const std::string& text : texts) {
    SCOPED_TRACE(text);
    ASSERT_LT(text.size(), 1024u);
    v1::DomainDescription description;
    const grpc::Status described = server.stub().DescribeDomain(
        server.Context().get(), DescribeInline(text), &description);
    EXPECT_TRUE(described.ok()) << described.error_message();
    const v1::Session session = server.Create(InlineModel(text));
    ASSERT_FALSE(session.session_id().empty());
  }
  const Memory after = server.memory();
  std::fprintf(stderr, "peak growth over %zu small texts at their limits: %ld KiB\n",
               texts.size(), after.peak_kib - before.peak_kib);
  // The stated bound is the plain build's: ASan's redzones and its
  // quarantine (freed memory kept, up to 256 MiB) raise the peak, and a
  // bomb still passes the looser bound by far.
  EXPECT_LT(after.peak_kib - before.peak_kib, (kSanitized ? 512 : 128) * 1024);
  // One row more than the first text's limit is refused, by name.
  v1::Session refused;
  const grpc::Status status = server.stub().CreateSession(
      server.Context().get(),
      InlineModel(Preamble(32769, 2, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n"), &refused);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("65538 rows of T, more than the limit of 65536"));
  // Logged without --v: refusals at a limit always are.
  EXPECT_THAT(server.Log(), HasSubstr("method=CreateSession session=- code=3"));
}

// A text of 1 MiB (a comment pads it: the limits count bytes, whatever
// they say) may hold 131 072 rows: at that edge it loads, its peak is
// within the bound docs/hardening.md states for 1 MiB, and the parse's
// scratch goes back to the system.
TEST(HostileMemory, AOneMebibyteTextAtItsLimitsLoadsAndGivesItsScratchBack) {
  HostileServer server;
  server.Start({"--max_model_bytes=8388608"});
  const std::string model = Preamble(65536, 2, 2) + "T: * : * : 0 1.0\nO: * : * : 0 1.0\n";
  std::string text = "#" + std::string((size_t{1} << 20) - model.size() - 2, '.') + "\n";
  text += model;
  ASSERT_EQ(text.size(), size_t{1} << 20);
  const Memory before = server.memory();
  const v1::Session session = server.Create(InlineModel(text));
  ASSERT_FALSE(session.session_id().empty());
  const Memory after = server.memory();
  std::fprintf(stderr, "1 MiB text at its limits: peak +%ld KiB, resident +%ld KiB\n",
               after.peak_kib - before.peak_kib, after.rss_kib - before.rss_kib);
  EXPECT_LT(after.peak_kib - before.peak_kib, 200 * 1024);
  // What stays is the model (about 40 bytes a row) and its planner. (A
  // sanitizer's allocator keeps freed memory in quarantine.)
  if (!kSanitized) {
    EXPECT_LT(after.rss_kib - before.rss_kib, 64 * 1024);
  }
  // One row more is refused.
  std::string over = text;
  over.replace(over.find("states: 65536"), 13, "states: 65537");
  v1::Session refused;
  const grpc::Status status =
      server.stub().CreateSession(server.Context().get(), InlineModel(over), &refused);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("131074 rows of T, more than the limit of 131072"));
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
