// Copyright 2026 The pomcpe Authors.
//
// Export round trip: every built-in domain that can list its states is
// written as a .pomdp file and parsed back, and the file's model has the
// built-in's start distribution and, for every state and action, the same
// outcomes with the same probabilities and rewards. Terminal states come back
// absorbing with reward 0. The built-ins' Transitions() are themselves held to
// their Step() by sampling, so the round trip checks the simulators.

#include <string>

#include "absl/container/flat_hash_map.h"
#include "domains/pomdp_file/file_model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/pomdp_file/writer.h"
#include "domains/registry.h"
#include "gtest/gtest.h"
#include "tests/transition_check.h"

namespace pomcpe {
namespace {

struct Case {
  const char* domain;
  const char* params;
};
constexpr Case kCases[] = {{"tiger", ""},
                           {"tiger", "accuracy=0.7"},
                           {"long_hallway", "k1=1,k2=1"},
                           {"long_hallway", "k1=2,k2=2,start=E"},
                           {"rocksample", "n=4,k=3"},
                           {"rocksample", "n=7,k=8"}};

std::unique_ptr<Model> Make(const Case& c) {
  absl::StatusOr<std::unique_ptr<Model>> m = MakeModel(c.domain, c.params);
  EXPECT_TRUE(m.ok()) << m.status();
  return *std::move(m);
}

TEST(PomdpExport, EveryBuiltinRoundTripsThroughAFileWithItsProbabilitiesAndRewards) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.domain) + " " + c.params);
    const std::unique_ptr<Model> builtin = Make(c);
    absl::StatusOr<std::string> text = WritePomdp(*builtin, "round trip");
    ASSERT_TRUE(text.ok()) << text.status();
    absl::StatusOr<Pomdp> parsed = ParsePomdp(*text, "export");
    ASSERT_TRUE(parsed.ok()) << parsed.status();
    absl::StatusOr<std::unique_ptr<FileModel>> file = FileModel::Create(*std::move(parsed));
    ASSERT_TRUE(file.ok()) << file.status();

    const std::vector<State> states = builtin->States();
    ASSERT_EQ((*file)->num_states(), static_cast<int64_t>(states.size()));
    ASSERT_EQ((*file)->num_actions(), builtin->num_actions());
    ASSERT_EQ((*file)->num_observations(), builtin->num_observations());
    EXPECT_DOUBLE_EQ((*file)->discount(), builtin->discount());
    absl::flat_hash_map<State, int> index;
    for (size_t i = 0; i < states.size(); ++i) index[states[i]] = static_cast<int>(i);

    std::vector<double> start(states.size(), 0.0);
    for (const auto& [s, p] : builtin->InitialDistribution()) start[index.at(s)] += p;
    for (size_t i = 0; i < states.size(); ++i) {
      ASSERT_NEAR((*file)->pomdp().start[i], start[i], 1e-12) << i;
    }
    for (size_t i = 0; i < states.size(); ++i) {
      for (int a = 0; a < builtin->num_actions(); ++a) {
        std::map<std::pair<int, int>, std::pair<double, double>> want;  // (s', o) -> (p, r)
        if (builtin->IsTerminal(states[i])) {
          // Absorbing: stays, pays nothing (any observation).
          for (const Transition& t : (*file)->Transitions(i, a)) {
            ASSERT_EQ(t.next, i);
            ASSERT_EQ(t.reward, 0);
          }
          continue;
        }
        for (const Transition& t : builtin->Transitions(states[i], a)) {
          auto& [p, r] = want[{index.at(t.next), t.observation}];
          p += t.probability;
          r = t.reward;
        }
        const std::vector<Transition> got = (*file)->Transitions(i, a);
        ASSERT_EQ(got.size(), want.size()) << builtin->StateToString(states[i]) << " a=" << a;
        for (const Transition& t : got) {
          auto it = want.find({static_cast<int>(t.next), t.observation});
          ASSERT_NE(it, want.end()) << builtin->StateToString(states[i]) << " a=" << a;
          ASSERT_NEAR(t.probability, it->second.first, 1e-12);
          ASSERT_EQ(t.reward, it->second.second);
        }
      }
    }
  }
}

TEST(PomdpExport, ExportingTheParsedFileAgainGivesTheSameText) {
  for (const Case& c : {kCases[0], kCases[2], kCases[4]}) {
    SCOPED_TRACE(c.domain);
    absl::StatusOr<std::string> first = WritePomdp(*Make(c), "h");
    ASSERT_TRUE(first.ok());
    absl::StatusOr<Pomdp> parsed = ParsePomdp(*first, "export");
    ASSERT_TRUE(parsed.ok()) << parsed.status();
    absl::StatusOr<std::unique_ptr<FileModel>> file = FileModel::Create(*std::move(parsed));
    ASSERT_TRUE(file.ok());
    absl::StatusOr<std::string> second = WritePomdp(**file, "h");
    ASSERT_TRUE(second.ok());
    EXPECT_EQ(*first, *second);
  }
}

// Found by the fuzzer's seeds: renormalised rows once held 1.0000000000000002,
// which the writer wrote and the parser (rightly) refused.
TEST(PomdpExport, EveryClassicFileExportsAndReadsBackToTheSameModel) {
  for (const char* file : {"tiger.95.pomdp", "4x3.95.pomdp", "cheese.95.pomdp", "hallway.pomdp",
                           "hallway2.pomdp", "mit.pomdp", "1d.noisy.pomdp", "web-ad.pomdp",
                           "tagavoid.pomdp"}) {
    SCOPED_TRACE(file);
    absl::StatusOr<Pomdp> original =
        ReadPomdpFile(std::string(POMCPE_MODELS_DIR) + "/" + file);
    ASSERT_TRUE(original.ok()) << original.status();
    absl::StatusOr<std::unique_ptr<FileModel>> model = FileModel::Create(*original);
    ASSERT_TRUE(model.ok());
    absl::StatusOr<std::string> text = WritePomdp(**model, file);
    ASSERT_TRUE(text.ok()) << text.status();
    absl::StatusOr<Pomdp> again = ParsePomdp(*text, "export");
    ASSERT_TRUE(again.ok()) << again.status();
    absl::StatusOr<std::unique_ptr<FileModel>> reread = FileModel::Create(*again);
    ASSERT_TRUE(reread.ok());
    for (int s = 0; s < original->num_states; ++s) {
      for (int a = 0; a < original->num_actions; ++a) {
        const std::vector<Transition> want = (*model)->Transitions(s, a);
        const std::vector<Transition> got = (*reread)->Transitions(s, a);
        ASSERT_EQ(want.size(), got.size());
        for (size_t i = 0; i < want.size(); ++i) {
          ASSERT_EQ(want[i].next, got[i].next);
          ASSERT_EQ(want[i].observation, got[i].observation);
          ASSERT_NEAR(want[i].probability, got[i].probability, 1e-12);
          ASSERT_EQ(want[i].reward, got[i].reward);
        }
      }
    }
  }
}

TEST(PomdpExport, BuiltinTransitionsAreWhatStepDraws) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.domain) + " " + c.params);
    const std::unique_ptr<Model> model = Make(c);
    const std::vector<State> states = model->States();
    // A spread of states, every action, fewer draws for the big ones.
    const size_t stride = std::max<size_t>(1, states.size() / 6);
    for (size_t i = 0; i < states.size(); i += stride) {
      if (model->IsTerminal(states[i])) continue;
      for (int a = 0; a < model->num_actions(); ++a) {
        ExpectStepFollowsTransitions(*model, states[i], a, 20000);
      }
    }
  }
}

TEST(PomdpExport, AModelThatCannotListItsStatesIsRefused) {
  class Opaque : public Model {
   public:
    std::string name() const override { return "opaque"; }
    int num_actions() const override { return 1; }
    int num_observations() const override { return 1; }
    std::string ActionName(int) const override { return "a"; }
    std::string ObservationName(int) const override { return "o"; }
    std::string StateToString(State) const override { return "s"; }
    double discount() const override { return 0.9; }
    double min_reward() const override { return 0; }
    double max_reward() const override { return 0; }
    bool episodic() const override { return false; }
    State SampleInitialState(Rng&) const override { return 0; }
    StepResult Step(State s, int, Rng&) const override { return {s, 0, 0, false, Outcome::kNone}; }
    bool IsTerminal(State) const override { return false; }
  };
  absl::StatusOr<std::string> text = WritePomdp(Opaque(), "");
  EXPECT_EQ(text.status().code(), absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace pomcpe
