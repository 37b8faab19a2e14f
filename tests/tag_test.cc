// Copyright 2026 The pomcpe Authors.
//
// The example Tag plugin (examples/plugins/tag), loaded as a server loads
// it, held to facts derived by hand from its layout and rules, and compared
// transition by transition with the classic tagavoid.pomdp.

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "domains/plugins.h"
#include "domains/pomdp_file/writer.h"
#include "domains/registry.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

// Cells of the layout (examples/plugins/tag/tag.cc): 0-9 the bottom row,
// 10-19 above it, 20-28 the room above columns 5-7.
State S(int robot, int opponent) { return static_cast<State>(robot * 30 + opponent); }
enum { kNorth = 0, kSouth, kEast, kWest, kTag };

std::unique_ptr<Model> LoadTag() {
  const absl::Status loaded = LoadDomainPlugins(TAG_PLUGIN);
  EXPECT_TRUE(loaded.ok()) << loaded;
  absl::StatusOr<std::unique_ptr<Model>> tag = MakeModel("tag", "");
  EXPECT_TRUE(tag.ok()) << tag.status();
  return tag.ok() ? *std::move(tag) : nullptr;
}

std::map<State, double> NextStates(const Model& m, State s, int a) {
  std::map<State, double> out;
  for (const Transition& t : m.Transitions(s, a)) out[t.next] += t.probability;
  return out;
}

TEST(TagPlugin, SizesRewardsAndTheStartAreThePapers) {
  std::unique_ptr<Model> tag = LoadTag();
  ASSERT_NE(tag, nullptr);
  EXPECT_EQ(tag->num_states(), 870);
  EXPECT_EQ(tag->num_actions(), 5);
  EXPECT_EQ(tag->num_observations(), 30);
  EXPECT_EQ(tag->discount(), 0.95);
  EXPECT_EQ(tag->min_reward(), -10);
  EXPECT_EQ(tag->max_reward(), 10);
  double total = 0;
  for (const auto& [s, p] : tag->InitialDistribution()) {
    EXPECT_FALSE(tag->IsTerminal(s));
    EXPECT_DOUBLE_EQ(p, 1.0 / 841);
    total += p;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(tag->InitialDistribution().size(), 841u);
}

TEST(TagPlugin, MovesFollowTheLayoutAndWallsStopThem) {
  std::unique_ptr<Model> tag = LoadTag();
  ASSERT_NE(tag, nullptr);
  // The robot's cell is its observation (the opponent far away in 28).
  auto robot_after = [&](int robot, int action) {
    return tag->Transitions(S(robot, 28), action).front().observation;
  };
  EXPECT_EQ(robot_after(0, kNorth), 10);
  EXPECT_EQ(robot_after(0, kWest), 0);    // the west wall
  EXPECT_EQ(robot_after(0, kSouth), 0);   // the south wall
  EXPECT_EQ(robot_after(14, kNorth), 14); // no room above column 4
  EXPECT_EQ(robot_after(15, kNorth), 20);
  EXPECT_EQ(robot_after(20, kNorth), 23);
  EXPECT_EQ(robot_after(25, kEast), 25);  // the room's east wall
  EXPECT_EQ(robot_after(19, kEast), 19);
  for (const Transition& t : tag->Transitions(S(3, 28), kNorth)) EXPECT_EQ(t.reward, -1);
}

TEST(TagPlugin, TheOpponentFleesWithProbabilityPointEight) {
  std::unique_ptr<Model> tag = LoadTag();
  ASSERT_NE(tag, nullptr);
  // Robot 0 goes north to 10; the opponent in 9 is east of it (east is a
  // wall: no step) and level with it (north to 19 with 0.2, south a wall):
  // it stays with 0.8.
  std::map<State, double> next = NextStates(*tag, S(0, 9), kNorth);
  ASSERT_EQ(next.size(), 2u);
  EXPECT_NEAR(next[S(10, 9)], 0.8, 1e-12);
  EXPECT_NEAR(next[S(10, 19)], 0.2, 1e-12);
  // The opponent flees from where the robot was, not where it goes: robot
  // 0 goes north to 10; the opponent in 1 is east of 0 (to 2 with 0.4) and
  // level with it (north to 11 with 0.2, south a wall).
  next = NextStates(*tag, S(0, 1), kNorth);
  ASSERT_EQ(next.size(), 3u);
  EXPECT_NEAR(next[S(10, 1)], 0.4, 1e-12);
  EXPECT_NEAR(next[S(10, 2)], 0.4, 1e-12);
  EXPECT_NEAR(next[S(10, 11)], 0.2, 1e-12);
  // A Tag that misses costs 10 and moves no one.
  const std::vector<Transition> missed = tag->Transitions(S(0, 12), kTag);
  ASSERT_EQ(missed.size(), 1u);
  EXPECT_EQ(missed[0].next, S(0, 12));
  EXPECT_EQ(missed[0].reward, -10);
  EXPECT_EQ(missed[0].observation, 0);
}

TEST(TagPlugin, TaggingInTheSameCellEndsTheEpisodeWithTen) {
  std::unique_ptr<Model> tag = LoadTag();
  ASSERT_NE(tag, nullptr);
  const std::vector<Transition> t = tag->Transitions(S(24, 24), kTag);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].reward, 10);
  EXPECT_EQ(t[0].probability, 1);
  EXPECT_TRUE(tag->IsTerminal(t[0].next));
  EXPECT_EQ(tag->ObservationName(t[0].observation), "opponent_here");
  Rng rng(7);
  const StepResult step = tag->Step(S(24, 24), kTag, rng);
  EXPECT_TRUE(step.terminal);
  EXPECT_EQ(step.outcome, Outcome::kSuccess);
}

TEST(TagPlugin, StepSamplesTheListedDistribution) {
  std::unique_ptr<Model> tag = LoadTag();
  ASSERT_NE(tag, nullptr);
  Rng rng(11);
  for (State s : {S(5, 17), S(12, 12), S(26, 0)}) {
    for (int a = 0; a < 5; ++a) {
      if (tag->IsTerminal(s)) continue;
      std::map<State, double> want = NextStates(*tag, s, a);
      double sum = 0;
      for (const auto& [next, p] : want) sum += p;
      EXPECT_NEAR(sum, 1.0, 1e-12);
      constexpr int kDraws = 20000;
      std::map<State, int> seen;
      for (int i = 0; i < kDraws; ++i) ++seen[tag->Step(s, a, rng).next];
      for (const auto& [next, n] : seen) {
        ASSERT_TRUE(want.count(next)) << "state " << s << " action " << a;
        // 5 standard deviations of a binomial share.
        const double p = want[next];
        EXPECT_NEAR(n / double(kDraws), p, 5 * std::sqrt(p * (1 - p) / kDraws) + 1e-9);
      }
    }
  }
}

// Where tagavoid.pomdp's opponent does not follow the rule it follows in
// the other 837 untagged states (and the paper's): co-located in 19 it
// moves with 1/4s (the rule gives 0.2s), co-located in 27 with 1/6s, from
// 23 with the robot in 25 it jumps two cells east to 25 (the rule: north
// to 26), and from 24 with the robot in 27 it stays with 0.4 (the rule:
// south to 21 with 0.4). The plugin keeps the rule everywhere.
bool FileQuirk(State s) {
  return s == S(19, 19) || s == S(27, 27) || s == S(25, 23) || s == S(27, 24);
}

// Every (state, action) of the file against the plugin: the same next
// states with the same probabilities, observations and rewards, except
// where the plugin ends the episode (entering a tagged state, and the tagged
// states themselves), which the file writes as absorbing states, and the
// file's four quirks.
void ExpectSameAsTagavoid(const Model& tag, const Model& file) {
  ASSERT_EQ(file.num_states(), tag.num_states());
  ASSERT_EQ(file.num_actions(), tag.num_actions());
  ASSERT_EQ(file.num_observations(), tag.num_observations());
  int compared = 0;
  for (State s = 0; s < 870; ++s) {
    for (int a = 0; a < 5; ++a) {
      if (tag.IsTerminal(s)) {
        // Tagged: absorbing in the file, a move costing 1 and Catch nothing.
        for (const Transition& t : file.Transitions(s, a)) {
          EXPECT_EQ(t.next, s);
          EXPECT_EQ(t.reward, a == kTag ? 0.0 : -1.0) << "state " << s << " action " << a;
        }
        continue;
      }
      std::map<std::pair<State, int>, std::pair<double, double>> want, got;
      for (const Transition& t : tag.Transitions(s, a)) {
        // Entering a tagged state: the file says the robot's cell, not "yes".
        const int observation =
            tag.IsTerminal(t.next) ? static_cast<int>(s / 30) : t.observation;
        auto& [p, r] = want[{t.next, observation}];
        p += t.probability;
        r = t.reward;
      }
      for (const Transition& t : file.Transitions(s, a)) {
        auto& [p, r] = got[{t.next, t.observation}];
        p += t.probability;
        r = t.reward;
      }
      if (FileQuirk(s) && a != kTag) {
        EXPECT_NE(got, want) << "state " << s << " action " << a << " is no longer a quirk";
        continue;
      }
      ASSERT_EQ(got.size(), want.size()) << "state " << s << " action " << a;
      for (const auto& [key, pr] : want) {
        ASSERT_TRUE(got.count(key)) << "state " << s << " action " << a << " next " << key.first;
        // The file writes probabilities to 6 decimals (0.200000, 0.600000).
        EXPECT_NEAR(got[key].first, pr.first, 1e-6) << "state " << s << " action " << a;
        EXPECT_EQ(got[key].second, pr.second) << "state " << s << " action " << a;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 841 * 5 - 4 * 4);
}

absl::StatusOr<std::unique_ptr<Model>> Tagavoid() {
  return MakeModel("pomdp_file", "path=" POMCPE_MODELS_DIR "/tagavoid.pomdp,rollout=random");
}

TEST(TagPlugin, MatchesTagavoidPomdpTransitionByTransitionButForTheTaggedStates) {
  std::unique_ptr<Model> tag = LoadTag();
  ASSERT_NE(tag, nullptr);
  absl::StatusOr<std::unique_ptr<Model>> file = Tagavoid();
  ASSERT_TRUE(file.ok()) << file.status();
  ExpectSameAsTagavoid(*tag, **file);
  // The same start: uniform over the 841 untagged states.
  std::map<State, double> start;
  for (const auto& [s, p] : (*file)->InitialDistribution()) start[s] += p;
  EXPECT_EQ(start.size(), 841u);
  for (const auto& [s, p] : tag->InitialDistribution()) EXPECT_NEAR(start[s], p, 1e-6);
}

TEST(TagPlugin, ItsExportedPomdpFileMatchesTagavoidButForTheTaggedStates) {
  std::unique_ptr<Model> tag = LoadTag();
  ASSERT_NE(tag, nullptr);
  absl::StatusOr<std::string> text = WritePomdp(*tag, "the Tag plugin");
  ASSERT_TRUE(text.ok()) << text.status();
  absl::StatusOr<std::unique_ptr<Model>> exported =
      MakePomdpModelFromText("rollout=random", *text, "tag.pomdp");
  ASSERT_TRUE(exported.ok()) << exported.status();
  absl::StatusOr<std::unique_ptr<Model>> file = Tagavoid();
  ASSERT_TRUE(file.ok()) << file.status();
  for (State s = 0; s < 870; ++s) {
    for (int a = 0; a < 5; ++a) {
      std::map<std::pair<State, int>, double> want, got;
      if (tag->IsTerminal(s)) {
        // The export writes a tagged state as absorbing with reward 0.
        for (const Transition& t : (*exported)->Transitions(s, a)) {
          EXPECT_EQ(t.next, s);
          EXPECT_EQ(t.reward, 0);
        }
        continue;
      }
      for (const Transition& t : (*exported)->Transitions(s, a)) {
        want[{t.next, tag->IsTerminal(t.next) ? static_cast<int>(s / 30) : t.observation}] +=
            t.probability;
      }
      for (const Transition& t : (*file)->Transitions(s, a)) {
        got[{t.next, t.observation}] += t.probability;
      }
      if (FileQuirk(s) && a != kTag) continue;
      ASSERT_EQ(got.size(), want.size()) << "state " << s << " action " << a;
      for (const auto& [key, p] : want) EXPECT_NEAR(got[key], p, 1e-6);
    }
  }
}

}  // namespace
}  // namespace pomcpe
