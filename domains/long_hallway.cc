// Copyright 2026 The pomcpe Authors.

#include "domains/long_hallway.h"

#include <cassert>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace pomcpe {
namespace {

constexpr int kDx[4] = {0, 1, 0, -1};
constexpr int kDy[4] = {1, 0, -1, 0};
constexpr const char* kHeadingNames[4] = {"north", "east", "south", "west"};

struct Decoded {
  int hallway, room, heading;
};

}  // namespace

LongHallway::LongHallway(int k1, int k2, bool start_at_e)
    : k1_(k1), k2_(k2), start_at_e_(start_at_e), y_top_(k2 + k1 + 2) {
  auto add = [this](int x, int y, std::string name) {
    rooms_.push_back(Room{x, y, std::move(name), {-1, -1, -1, -1}});
  };
  add(0, 0, "A");
  for (int i = 1; i <= k2; ++i) add(0, i, absl::StrCat("lower", i));
  add(0, k2 + 1, "D");
  add(1, k2 + 1, "E");
  add(2, k2 + 1, "F");
  room_f_ = num_rooms() - 1;
  for (int i = 1; i <= k1; ++i) add(0, k2 + 1 + i, absl::StrCat("upper", i));
  add(0, y_top_, "K");
  add(-1, y_top_, "west1");
  add(-2, y_top_, "west2");
  star_west_ = num_rooms() - 1;
  add(1, y_top_, "east1");
  add(2, y_top_, "east2");
  star_east_ = num_rooms() - 1;
  for (Room& room : rooms_) {
    for (int h = 0; h < 4; ++h) {
      room.neighbour[h] = RoomAt(room.x + kDx[h], room.y + kDy[h]);
    }
  }
  // Step() needs the observation of every state it reaches; a table lookup
  // instead of decoding was a quarter of a search's time (perf, bench/).
  observation_of_.resize(static_cast<size_t>(num_states()));
  for (State state = 0; state < static_cast<State>(num_states()); ++state) {
    observation_of_[state] = static_cast<uint8_t>(ComputeObservation(state));
  }
}

int LongHallway::RoomAt(int x, int y) const {
  for (int i = 0; i < num_rooms(); ++i) {
    if (rooms_[i].x == x && rooms_[i].y == y) return i;
  }
  return -1;
}

State LongHallway::MakeState(Hallway hallway, int x, int y,
                             Heading heading) const {
  const int room = RoomAt(x, y);
  assert(room >= 0);
  return (static_cast<State>(hallway) * num_rooms() + room) * 4 + heading;
}

static Decoded Decode(State s, int rooms) {
  return Decoded{static_cast<int>(s / 4 / rooms), static_cast<int>(s / 4 % rooms),
                 static_cast<int>(s % 4)};
}

std::string LongHallway::ActionName(int a) const {
  static constexpr const char* kNames[5] = {"wait", "forward", "backward",
                                            "turn_left", "turn_right"};
  return kNames[a];
}

std::string LongHallway::ObservationName(int o) const {
  static constexpr const char* kSides[4] = {"front", "back", "left", "right"};
  std::vector<std::string> walls;
  for (int bit = 0; bit < 4; ++bit) {
    if (o & (1 << bit)) walls.push_back(kSides[bit]);
  }
  std::string name =
      absl::StrCat("walls_", walls.empty() ? "none" : absl::StrJoin(walls, "_"));
  const int kind = o / 16;
  if (kind == 1) absl::StrAppend(&name, "_left_room");
  if (kind == 2) absl::StrAppend(&name, "_right_room");
  return name;
}

std::string LongHallway::StateToString(State s) const {
  const Decoded d = Decode(s, num_rooms());
  return absl::StrCat(d.hallway == kLeftHallway ? "L" : "R", "/",
                      rooms_[d.room].name, "/", kHeadingNames[d.heading]);
}

State LongHallway::SampleInitialState(Rng& rng) const {
  const Hallway hallway = rng.Bernoulli(0.5) ? kRightHallway : kLeftHallway;
  return start_at_e_ ? MakeState(hallway, 1, k2_ + 1, kWest)
                     : MakeState(hallway, 0, 0, kNorth);
}

bool LongHallway::IsTerminal(State s) const {
  const int room = Decode(s, num_rooms()).room;
  return room == star_west_ || room == star_east_;
}

int LongHallway::ComputeObservation(State s) const {
  const Decoded d = Decode(s, num_rooms());
  const Room& room = rooms_[d.room];
  // front, back, left, right relative to the heading.
  const int sides[4] = {d.heading, (d.heading + 2) % 4, (d.heading + 3) % 4,
                        (d.heading + 1) % 4};
  int bits = 0;
  for (int i = 0; i < 4; ++i) {
    if (room.neighbour[sides[i]] < 0) bits |= 1 << i;
  }
  int kind = 0;
  if (d.room == room_f_) kind = d.hallway == kLeftHallway ? 1 : 2;
  return kind * 16 + bits;
}

std::vector<State> LongHallway::States() const {
  std::vector<State> states(static_cast<size_t>(num_states()));
  for (size_t i = 0; i < states.size(); ++i) states[i] = static_cast<State>(i);
  return states;
}

std::vector<std::pair<State, double>> LongHallway::InitialDistribution() const {
  std::vector<std::pair<State, double>> out;
  for (Hallway h : {kLeftHallway, kRightHallway}) {
    out.emplace_back(start_at_e_ ? MakeState(h, 1, k2_ + 1, kWest) : MakeState(h, 0, 0, kNorth),
                     0.5);
  }
  return out;
}

// Deterministic: the one outcome Step() produces.
std::vector<Transition> LongHallway::Transitions(State s, int action) const {
  Rng unused(0);
  const StepResult r = Step(s, action, unused);
  return {{r.next, r.observation, r.reward, 1.0}};
}

StepResult LongHallway::Step(State s, int action, Rng& /*rng*/) const {
  Decoded d = Decode(s, num_rooms());
  switch (action) {
    case kForward:
    case kBackward: {
      const int direction = action == kForward ? d.heading : (d.heading + 2) % 4;
      const int next = rooms_[d.room].neighbour[direction];
      if (next >= 0) d.room = next;
      break;
    }
    case kTurnLeft:
      d.heading = (d.heading + 3) % 4;
      break;
    case kTurnRight:
      d.heading = (d.heading + 1) % 4;
      break;
    default:  // kWait
      break;
  }
  StepResult result;
  result.next = (static_cast<State>(d.hallway) * num_rooms() + d.room) * 4 + d.heading;
  result.observation = ObservationOf(result.next);
  result.terminal = d.room == star_west_ || d.room == star_east_;
  result.reward = -1;
  result.outcome = Outcome::kNone;
  if (result.terminal) {
    const int star = d.hallway == kLeftHallway ? star_west_ : star_east_;
    const bool success = d.room == star;
    result.reward = success ? 100 : -100;
    result.outcome = success ? Outcome::kSuccess : Outcome::kFailure;
  }
  return result;
}

Model::RolloutReturn LongHallway::Rollout(State s, uint64_t memory, int max_steps, double gamma,
                               Rng& rng) const {
  return RunRollout(*this, s, memory, max_steps, gamma, rng);
}

}  // namespace pomcpe
