// Copyright 2026 The pomcpe Authors.
//
// Long Hallway(k1, k2): the benchmark of Pokharel's thesis, with every
// detail the thesis leaves open fixed as below. Two identical hallways, L and R, each on a grid (x east,
// y north):
//
//   (-2,yK) (-1,yK) K(0,yK) (1,yK) (2,yK)      yK = k2 + k1 + 2
//                   (0, k2+k1+1) .. (0, k2+2)  upper corridor (k1 rooms)
//                   D(0,k2+1) E(1,k2+1) F(2,k2+1)
//                   (0, k2) .. (0, 1)          lower corridor (k2 rooms)
//                   A(0,0)
//
// In L the west end (-2,yK) holds the star (+100) and the east end the trap
// (-100); in R they are swapped. Only room F tells the hallways apart: its
// observation says "left" in L and "right" in R. The agent starts in A facing
// north (or in E facing west with start=E) in L or R with equal probability,
// and must walk to F to learn which hallway it is in before it reaches the
// top row, 7 + k1 actions later. Moves are deterministic; a move into a wall
// leaves the agent in place; every action costs -1 except the one that enters
// the star or the trap.
//
// State encoding: ((hallway * rooms) + room) * 4 + heading, heading 0..3 =
// north, east, south, west. Observation: kind * 16 + wall bits, bits
// front = 1, back = 2, left = 4, right = 8 relative to the heading, kind 0 =
// ordinary, 1 = F of L, 2 = F of R.

#ifndef POMCPE_DOMAINS_LONG_HALLWAY_H_
#define POMCPE_DOMAINS_LONG_HALLWAY_H_

#include <string>
#include <vector>

#include "pomcpe/model.h"

namespace pomcpe {

class LongHallway final : public Model {
 public:
  enum Action { kWait = 0, kForward, kBackward, kTurnLeft, kTurnRight };
  enum Heading { kNorth = 0, kEast, kSouth, kWest };
  enum Hallway { kLeftHallway = 0, kRightHallway = 1 };

  // k1, k2 >= 0; start_at_e selects the modified start (room E facing west).
  LongHallway(int k1, int k2, bool start_at_e);

  std::string name() const override { return "long_hallway"; }
  int num_actions() const override { return 5; }
  int num_observations() const override { return 48; }
  int64_t num_states() const override { return 2 * num_rooms() * 4; }
  std::string ActionName(int a) const override;
  std::string ObservationName(int o) const override;
  std::string StateToString(State s) const override;
  double discount() const override { return 0.95; }
  double min_reward() const override { return -100; }
  double max_reward() const override { return 100; }
  bool episodic() const override { return true; }
  State SampleInitialState(Rng& rng) const override;
  StepResult Step(State s, int action, Rng& rng) const override;
  // Step bound statically (Model::Rollout).
  RolloutReturn Rollout(State s, uint64_t memory, int max_steps, double gamma,
                        Rng& rng) const override;
  bool IsTerminal(State s) const override;

  bool enumerable() const override { return true; }
  std::vector<State> States() const override;
  std::vector<std::pair<State, double>> InitialDistribution() const override;
  std::vector<Transition> Transitions(State s, int action) const override;

  int num_rooms() const { return static_cast<int>(rooms_.size()); }
  int k1() const { return k1_; }
  int k2() const { return k2_; }

  // Encodes a state from its parts; the room is given by its grid cell, which
  // must exist.
  State MakeState(Hallway hallway, int x, int y, Heading heading) const;
  // The deterministic observation an agent makes in state s.
  int ObservationOf(State s) const { return observation_of_[s]; }
  int ComputeObservation(State s) const;

 private:
  struct Room {
    int x, y;
    std::string name;
    // Index of the neighbouring room per compass direction, or -1 for a wall.
    int neighbour[4];
  };
  int RoomAt(int x, int y) const;

  int k1_, k2_;
  bool start_at_e_;
  int y_top_;
  std::vector<Room> rooms_;
  std::vector<uint8_t> observation_of_;  // per state: observations are < 48
  int room_f_, star_west_, star_east_;  // rooms: F, (-2,yK), (2,yK)
};

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_LONG_HALLWAY_H_
