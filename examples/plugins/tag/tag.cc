// Copyright 2026 The pomcpe Authors.
//
// Tag (Pineau, Gordon & Thrun, "Point-based value iteration: An anytime
// algorithm for POMDPs", IJCAI 2003, section 5.2) as a pomcpe domain plugin,
// built against the installed SDK alone (pomcpe/plugin.h).
//
// A robot and an opponent move on 29 cells: a 10 x 2 corridor with a 3 x 3
// room above its columns 5-7:
//
//                   26 27 28
//                   23 24 25
//                   20 21 22
//    10 11 12 13 14 15 16 17 18 19
//     0  1  2  3  4  5  6  7  8  9
//
// Actions North, South, East, West (-1 each; a move into a wall stays) and
// Tag: +10 when both are in one cell (the episode ends), -10 otherwise. The
// robot sees its own cell, and the opponent only when they share one after
// a move. With each move the opponent flees from where the robot was: with
// probability 0.2 it stays; with 0.4 it steps away along x and with 0.4
// away along y (each way with 0.2 when level on that axis); a step into a
// wall is no step. A Tag that misses moves no one. Both start uniformly at
// random, in any two cells (1/841 each). Discount 0.95.
//
// The paper leaves open whom the opponent flees (the robot before or after
// its move) and whether it moves on a missed Tag; this follows the classic
// file of the problem, tagavoid.pomdp (AdaCompNUS/sarsop
// examples/POMDP/TagAvoid.pomdp, the encoding of SARSOP's Tag results), in
// both. What differs from that file is only what happens once the opponent
// is tagged (here the episode ends; in the file the tagged states are
// absorbing, every move there costs -1 and Catch 0, and the observation on
// entering them is the robot's cell instead of "yes"), and four states where
// the file's opponent breaks its own rule (co-located in 19 and in 27, the
// opponent in 23 with the robot in 25, in 24 with the robot in 27:
// tests/tag_test.cc lists what the file does there).
// `pomcpe-experiment --domain_plugins=tag.so --domain=tag
// --export_pomdp=tag.pomdp` writes this model out, and tests/tag_test.cc
// compares it with the file transition by transition.
//
// State: robot * 30 + opponent, opponent 29 meaning tagged (terminal).
// Observation: the robot's cell, or 29 when the opponent is in it.

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "pomcpe/plugin.h"

namespace {

using pomcpe::State;

constexpr int kCells = 29;
constexpr int kTagged = 29;  // the opponent's "cell" once tagged
constexpr int kSeen = 29;    // the observation "opponent here"
enum Action { kNorth = 0, kSouth, kEast, kWest, kTag };

struct Cell {
  int x, y;
};

// Cell i's coordinates (x east, y north), in the numbering above.
constexpr std::array<Cell, kCells> kLayout = [] {
  std::array<Cell, kCells> cells{};
  for (int i = 0; i < 20; ++i) cells[i] = {i % 10, i / 10};
  for (int i = 0; i < 9; ++i) cells[20 + i] = {5 + i % 3, 2 + i / 3};
  return cells;
}();

int CellAt(int x, int y) {
  for (int i = 0; i < kCells; ++i) {
    if (kLayout[i].x == x && kLayout[i].y == y) return i;
  }
  return -1;
}

// Where a step from `cell` by (dx, dy) lands; a wall leaves it in place.
int Move(int cell, int dx, int dy) {
  const int to = CellAt(kLayout[cell].x + dx, kLayout[cell].y + dy);
  return to < 0 ? cell : to;
}

int MoveByAction(int cell, int action) {
  switch (action) {
    case kNorth: return Move(cell, 0, 1);
    case kSouth: return Move(cell, 0, -1);
    case kEast: return Move(cell, 1, 0);
    case kWest: return Move(cell, -1, 0);
    default: return cell;
  }
}

class Tag final : public pomcpe::Model {
 public:
  // Every move is looked up, not computed: the layout is walked once here.
  Tag() {
    for (int robot = 0; robot < kCells; ++robot) {
      for (int action = 0; action < 5; ++action) moves_[robot][action] = MoveByAction(robot, action);
      for (int opponent = 0; opponent < kCells; ++opponent) {
        escapes_[robot][opponent] = Escapes(robot, opponent);
      }
    }
  }

  std::string name() const override { return "tag"; }
  int num_actions() const override { return 5; }
  int num_observations() const override { return kCells + 1; }
  int64_t num_states() const override { return kCells * (kCells + 1); }
  std::string ActionName(int a) const override {
    static const char* const kNames[] = {"north", "south", "east", "west", "tag"};
    return kNames[a];
  }
  std::string ObservationName(int o) const override {
    return o == kSeen ? "opponent_here" : absl::StrCat("robot_at_", o);
  }
  std::string StateToString(State s) const override {
    const int opponent = Opponent(s);
    return absl::StrCat("robot ", Robot(s), ", opponent ",
                        opponent == kTagged ? std::string("tagged") : absl::StrCat(opponent));
  }
  double discount() const override { return 0.95; }
  double min_reward() const override { return -10; }
  double max_reward() const override { return 10; }
  bool episodic() const override { return true; }

  State SampleInitialState(pomcpe::Rng& rng) const override {
    const int robot = static_cast<int>(rng.Uniform(kCells));
    const int opponent = static_cast<int>(rng.Uniform(kCells));
    return Encode(robot, opponent);
  }

  // The search's rollouts with Step bound statically (this class is final).
  RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                        pomcpe::Rng& rng) const override {
    return pomcpe::RunRollout(*this, s, memory, max_steps, gamma, rng);
  }
  pomcpe::StepResult Step(State s, int action, pomcpe::Rng& rng) const override {
    const int robot = Robot(s);
    const int opponent = Opponent(s);
    if (action == kTag && robot == opponent) {
      return {Encode(robot, kTagged), kSeen, 10.0, true, pomcpe::Outcome::kSuccess};
    }
    if (action == kTag) return {s, Observe(robot, opponent), -10.0, false, pomcpe::Outcome::kNone};
    const int next_robot = moves_[robot][action];
    // The opponent's five possible cells, each with probability 0.2.
    const int next_opponent = escapes_[robot][opponent][rng.Uniform(5)];
    const State next = Encode(next_robot, next_opponent);
    return {next, Observe(next_robot, next_opponent), -1.0, false, pomcpe::Outcome::kNone};
  }

  bool IsTerminal(State s) const override { return Opponent(s) == kTagged; }
  bool IsValidState(State s) const override { return s < static_cast<State>(num_states()); }

  bool enumerable() const override { return true; }
  std::vector<State> States() const override {
    std::vector<State> all;
    for (State s = 0; s < static_cast<State>(num_states()); ++s) all.push_back(s);
    return all;
  }
  std::vector<std::pair<State, double>> InitialDistribution() const override {
    std::vector<std::pair<State, double>> out;
    for (int robot = 0; robot < kCells; ++robot) {
      for (int opponent = 0; opponent < kCells; ++opponent) {
        out.emplace_back(Encode(robot, opponent), 1.0 / (kCells * kCells));
      }
    }
    return out;
  }
  std::vector<pomcpe::Transition> Transitions(State s, int action) const override {
    const int robot = Robot(s);
    const int opponent = Opponent(s);
    if (action == kTag && robot == opponent) return {{Encode(robot, kTagged), kSeen, 10.0, 1.0}};
    if (action == kTag) return {{s, Observe(robot, opponent), -10.0, 1.0}};
    const int next_robot = MoveByAction(robot, action);
    std::vector<pomcpe::Transition> out;
    for (int next_opponent : escapes_[robot][opponent]) {
      bool merged = false;
      for (pomcpe::Transition& t : out) {
        if (t.next == Encode(next_robot, next_opponent)) {
          t.probability += 0.2;
          merged = true;
        }
      }
      if (!merged) {
        out.push_back({Encode(next_robot, next_opponent), Observe(next_robot, next_opponent),
                       -1.0, 0.2});
      }
    }
    return out;
  }

 private:
  static State Encode(int robot, int opponent) {
    return static_cast<State>(robot * (kCells + 1) + opponent);
  }
  static int Robot(State s) { return static_cast<int>(s / (kCells + 1)); }
  static int Opponent(State s) { return static_cast<int>(s % (kCells + 1)); }
  static int Observe(int robot, int opponent) { return robot == opponent ? kSeen : robot; }

  // The opponent's cell after its move from `opponent` while the robot was
  // in `robot`, five equally likely entries: stay, two steps along x and two
  // along y, each away from the robot (one each way when level), a wall
  // meaning no step.
  static std::array<int, 5> Escapes(int robot, int opponent) {
    const Cell r = kLayout[robot];
    const Cell o = kLayout[opponent];
    std::array<int, 5> out{};
    out[0] = opponent;
    if (o.x > r.x) {
      out[1] = out[2] = Move(opponent, 1, 0);
    } else if (o.x < r.x) {
      out[1] = out[2] = Move(opponent, -1, 0);
    } else {
      out[1] = Move(opponent, 1, 0);
      out[2] = Move(opponent, -1, 0);
    }
    if (o.y > r.y) {
      out[3] = out[4] = Move(opponent, 0, 1);
    } else if (o.y < r.y) {
      out[3] = out[4] = Move(opponent, 0, -1);
    } else {
      out[3] = Move(opponent, 0, 1);
      out[4] = Move(opponent, 0, -1);
    }
    return out;
  }

  std::array<std::array<int, 5>, kCells> moves_{};
  std::array<std::array<std::array<int, 5>, kCells>, kCells> escapes_{};
};

void RegisterTag(pomcpe::DomainRegistrar& registrar) {
  registrar.Add({"tag",
                 "Tag (Pineau, Gordon & Thrun 2003): catch an opponent that flees, seen only "
                 "in the robot's own cell; 870 states",
                 {},
                 [](const pomcpe::DomainParams&)
                     -> absl::StatusOr<std::unique_ptr<pomcpe::Model>> {
                   return std::make_unique<Tag>();
                 }});
}

}  // namespace

POMCPE_DOMAIN_PLUGIN(RegisterTag)
