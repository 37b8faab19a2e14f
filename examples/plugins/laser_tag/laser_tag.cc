// Copyright 2026 The pomcpe Authors.
//
// LaserTag as DESPOT defines it (Somani, Ye, Hsu & Lee, "DESPOT: Online
// POMDP Planning with Regularization", NIPS 2013, and Ye, Somani, Hsu & Lee,
// JAIR 58, 2017; the constants below are those of its code,
// AdaCompNUS/despot examples/cpp_models/tag/src/laser_tag/laser_tag.cpp and
// src/base/base_tag.cpp), as a pomcpe domain plugin built against the
// installed SDK alone. What only a plugin can do: its observation space has
// 59 290 001 values, beyond anything a .pomdp file can list.
//
// A robot chases an opponent on a 7 x 11 grid with 8 cells blocked
// (BaseTag::RandomMap(7, 11, 8)): 69 free cells. Actions north, east, south,
// west (-1 each; a move into a wall or an obstacle stays) and tag: +10 when
// both share a cell (the episode ends), -10 otherwise (DESPOT's TAG_REWARD).
// With every action that does not end the episode (a missed tag too) the
// opponent moves, away from the robot's cell before the robot's move: with
// probability 0.4 one step away along x and 0.4 away along y (0.2 each way
// on an axis where they are level), 0.2 it stays; a step into a wall or an
// obstacle is no step (BaseTag::OppTransitionDistribution). Discount 0.95.
//
// The robot never sees the opponent directly: after each step its laser
// measures eight ranges, north, east, south, west, north-east, south-east,
// south-west, north-west (DESPOT's Compass order). A beam stops at the first
// cell that is a wall, an obstacle or the opponent; its true range is the
// number of cells to that one, d, times the length of the direction (1, or
// sqrt(2) diagonally). The reading is that range shortened by the absolute
// value of a Gaussian with sigma 2.5 (noise_sigma_), in unit bins (unit_size_
// 1): reading r in 0 .. ceil(range) - 1 with probability
//   2 * (Phi((min(range, r + 1) - range) / sigma) - Phi((r - range) / sigma)),
// the r = 0 bin taking everything below 1 (LaserTag::Init). In the
// opponent's cell the robot reads 101 on every beam (same_loc_obs_): here
// the observation "opponent_here". DESPOT encodes the eight readings in 7
// bits each; here an observation is the readings in mixed radix, each beam's
// radix the largest reading it can make on this grid plus one (7 north and
// south, 11 east and west, 10 diagonally), and opponent_here the last value.
//
// The obstacles: DESPOT draws its 8 at random from the run's seed. Here
// obstacle_seed=0 (the default) is the fixed layout drawn below, so that
// sessions and results refer to one problem; obstacle_seed=N draws 8
// distinct cells with pomcpe's generator from N, as RandomMap does, and
// draws again while the free cells are not connected (a map RandomMap
// could make, where some cells could never meet).
//
// The start: DESPOT places both uniformly at random and gives its planner
// the robot's cell. A pomcpe session's first belief is the model's initial
// distribution, so robot_start=C:R (column C from the west, row R from the
// south, both from 0) is that known start, and robot_start=random (the
// default) makes the robot's cell unknown too: the opponent and the robot are
// uniform over the free cells, and the laser localises both.
//
// State: robot * 70 + opponent, both free-cell numbers (row by row from the
// south-west), opponent 69 meaning tagged (terminal).

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "pomcpe/plugin.h"

namespace {

using pomcpe::State;

constexpr int kRows = 7;
constexpr int kColumns = 11;
constexpr int kObstacles = 8;
constexpr int kCells = kRows * kColumns - kObstacles;  // 69
constexpr int kTagged = kCells;                         // the opponent once tagged
constexpr int kBeams = 8;
constexpr double kTagReward = 10;
enum Action { kNorth = 0, kEast, kSouth, kWest, kTag };

// DESPOT's Compass: the four moves first, then the diagonals.
constexpr int kDx[kBeams] = {0, 1, 0, -1, 1, 1, -1, -1};
constexpr int kDy[kBeams] = {1, 0, -1, 0, 1, -1, -1, 1};
constexpr const char* kBeamNames[kBeams] = {"n", "e", "s", "w", "ne", "se", "sw", "nw"};

// The largest range a beam can have in direction `b` on an empty grid, in
// cells: it leaves the grid after at most this many.
constexpr int MaxCells(int b) {
  return kDx[b] == 0 ? kRows : kDy[b] == 0 ? kColumns : (kRows < kColumns ? kRows : kColumns);
}

// The default obstacles, row 6 (north) first.
constexpr const char* kDefaultMap[kRows] = {
    "...........",  //
    "..#....#...",  //
    "....#......",  //
    ".#......#..",  //
    ".....#.....",  //
    "..#......#.",  //
    "...........",
};

struct Cell {
  int x, y;
};

class Grid {
 public:
  // `blocked[y][x]`, y from the south.
  explicit Grid(const std::array<std::array<bool, kColumns>, kRows>& blocked) {
    for (auto& row : index_) row.fill(-1);
    for (int y = 0; y < kRows; ++y) {
      for (int x = 0; x < kColumns; ++x) {
        if (blocked[y][x]) continue;
        index_[y][x] = static_cast<int>(cells_.size());
        cells_.push_back({x, y});
      }
    }
  }
  int size() const { return static_cast<int>(cells_.size()); }
  Cell cell(int i) const { return cells_[i]; }
  // The free cell at (x, y), or -1 for a wall or an obstacle.
  int At(int x, int y) const {
    if (x < 0 || x >= kColumns || y < 0 || y >= kRows) return -1;
    return index_[y][x];
  }
  bool Connected() const {
    std::vector<int> seen(cells_.size(), 0), stack = {0};
    seen[0] = 1;
    int reached = 1;
    while (!stack.empty()) {
      const Cell c = cells_[stack.back()];
      stack.pop_back();
      for (int b = 0; b < 4; ++b) {
        const int next = At(c.x + kDx[b], c.y + kDy[b]);
        if (next >= 0 && !seen[next]) {
          seen[next] = 1;
          ++reached;
          stack.push_back(next);
        }
      }
    }
    return reached == size();
  }

 private:
  std::vector<Cell> cells_;
  std::array<std::array<int, kColumns>, kRows> index_{};
};

Grid DefaultGrid() {
  std::array<std::array<bool, kColumns>, kRows> blocked{};
  for (int row = 0; row < kRows; ++row) {
    for (int x = 0; x < kColumns; ++x) blocked[kRows - 1 - row][x] = kDefaultMap[row][x] == '#';
  }
  return Grid(blocked);
}

Grid RandomGrid(uint64_t seed) {
  pomcpe::Rng rng(pomcpe::DeriveSeed(seed, 0x1a5e7));
  while (true) {
    std::array<std::array<bool, kColumns>, kRows> blocked{};
    for (int placed = 0; placed < kObstacles;) {
      const uint32_t p = rng.Uniform(kRows * kColumns);
      bool& b = blocked[p / kColumns][p % kColumns];
      if (!b) {
        b = true;
        ++placed;
      }
    }
    Grid grid(blocked);
    if (grid.Connected()) return grid;
  }
}

double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

class LaserTag final : public pomcpe::Model {
 public:
  LaserTag(Grid grid, double sigma, std::optional<int> robot_start)
      : grid_(std::move(grid)), robot_start_(robot_start) {
    int radix = 1;
    for (int b = 0; b < kBeams; ++b) {
      place_[b] = radix;
      radix_[b] = static_cast<int>(std::ceil(MaxCells(b) * Length(b)));
      radix *= radix_[b];
    }
    opponent_here_ = radix;
    // Cumulative reading distributions for every range a beam can have:
    // cdf_[diagonal][d][r] = P(reading <= r | d cells).
    for (int diagonal = 0; diagonal < 2; ++diagonal) {
      for (int d = 1; d <= kColumns; ++d) {
        const double range = d * (diagonal ? std::sqrt(2.0) : 1.0);
        std::vector<double>& cdf = cdf_[diagonal][d];
        for (int r = 0; r < std::ceil(range); ++r) {
          cdf.push_back(2 * Phi((std::min(range, r + 1.0) - range) / sigma));
        }
        cdf.back() = 1.0;  // the last bin takes what rounding left
      }
    }
    for (int robot = 0; robot < kCells; ++robot) {
      for (int a = 0; a < 5; ++a) moves_[robot][a] = a == kTag ? robot : Move(robot, kDx[a], kDy[a]);
      for (int opponent = 0; opponent < kCells; ++opponent) {
        escapes_[robot][opponent] = Escapes(robot, opponent);
        for (int b = 0; b < kBeams; ++b) cells_[robot][opponent][b] = BeamCells(robot, opponent, b);
      }
    }
  }

  std::string name() const override { return "laser_tag"; }
  int num_actions() const override { return 5; }
  int num_observations() const override { return opponent_here_ + 1; }
  int64_t num_states() const override { return kCells * (kCells + 1); }
  std::string ActionName(int a) const override {
    static const char* const kNames[] = {"north", "east", "south", "west", "tag"};
    return kNames[a];
  }
  // "n3_e0_s2_w7_ne1_se0_sw4_nw2": the eight readings, or "opponent_here".
  std::string ObservationName(int o) const override {
    if (o == opponent_here_) return "opponent_here";
    std::string out;
    for (int b = 0; b < kBeams; ++b) {
      absl::StrAppend(&out, b ? "_" : "", kBeamNames[b], (o / place_[b]) % radix_[b]);
    }
    return out;
  }
  int ObservationIndex(const std::string& name) const override {
    if (name == "opponent_here") return opponent_here_;
    const std::vector<std::string> parts = absl::StrSplit(name, '_');
    if (parts.size() != kBeams) return -1;
    int o = 0;
    for (int b = 0; b < kBeams; ++b) {
      const std::string prefix = kBeamNames[b];
      const std::string digits = parts[b].substr(std::min(prefix.size(), parts[b].size()));
      int reading;
      if (parts[b].compare(0, prefix.size(), prefix) != 0 || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos ||
          (digits.size() > 1 && digits[0] == '0') || !absl::SimpleAtoi(digits, &reading) ||
          reading >= radix_[b]) {
        return -1;
      }
      o += reading * place_[b];
    }
    return o;
  }
  std::string StateToString(State s) const override {
    const Cell r = grid_.cell(Robot(s));
    const int opponent = Opponent(s);
    if (opponent == kTagged) return absl::StrCat("robot (", r.x, ",", r.y, "), opponent tagged");
    const Cell o = grid_.cell(opponent);
    return absl::StrCat("robot (", r.x, ",", r.y, "), opponent (", o.x, ",", o.y, ")");
  }
  double discount() const override { return 0.95; }
  double min_reward() const override { return -kTagReward; }
  double max_reward() const override { return kTagReward; }
  bool episodic() const override { return true; }

  State SampleInitialState(pomcpe::Rng& rng) const override {
    const int robot = robot_start_ ? *robot_start_ : static_cast<int>(rng.Uniform(kCells));
    return Encode(robot, static_cast<int>(rng.Uniform(kCells)));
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
      return {Encode(robot, kTagged), opponent_here_, kTagReward, true, pomcpe::Outcome::kSuccess};
    }
    const int next_robot = moves_[robot][action];
    const int next_opponent = escapes_[robot][opponent][rng.Uniform(5)];
    return {Encode(next_robot, next_opponent), Observe(next_robot, next_opponent, rng),
            action == kTag ? -kTagReward : -1.0, false, pomcpe::Outcome::kNone};
  }

  // The product of the eight readings' probabilities (LaserTag::ObsProb):
  // the planner weighs its particles by it on every Advance, since a sampled
  // step almost never repeats the readings the robot really got.
  bool has_observation_probability() const override { return true; }
  double ObservationProbability(State next, int /*action*/, int o) const override {
    const int robot = Robot(next);
    const int opponent = Opponent(next);
    if (opponent == kTagged || robot == opponent) return o == opponent_here_ ? 1.0 : 0.0;
    if (o == opponent_here_) return 0.0;
    double p = 1;
    for (int b = 0; b < kBeams; ++b) {
      const std::vector<double>& cdf = cdf_[b >= 4][cells_[robot][opponent][b]];
      const size_t reading = static_cast<size_t>((o / place_[b]) % radix_[b]);
      if (reading >= cdf.size()) return 0.0;
      p *= cdf[reading] - (reading > 0 ? cdf[reading - 1] : 0.0);
    }
    return p;
  }

  bool IsTerminal(State s) const override { return Opponent(s) == kTagged; }
  bool IsValidState(State s) const override { return s < static_cast<State>(num_states()); }

 private:
  static State Encode(int robot, int opponent) {
    return static_cast<State>(robot * (kCells + 1) + opponent);
  }
  static int Robot(State s) { return static_cast<int>(s / (kCells + 1)); }
  static int Opponent(State s) { return static_cast<int>(s % (kCells + 1)); }
  static double Length(int b) { return kDx[b] != 0 && kDy[b] != 0 ? std::sqrt(2.0) : 1.0; }

  int Move(int cell, int dx, int dy) const {
    const Cell c = grid_.cell(cell);
    const int to = grid_.At(c.x + dx, c.y + dy);
    return to < 0 ? cell : to;
  }

  // The opponent's five equally likely next cells.
  std::array<int, 5> Escapes(int robot, int opponent) const {
    const Cell r = grid_.cell(robot);
    const Cell o = grid_.cell(opponent);
    std::array<int, 5> out{};
    out[0] = opponent;
    if (o.x == r.x) {
      out[1] = Move(opponent, 1, 0);
      out[2] = Move(opponent, -1, 0);
    } else {
      out[1] = out[2] = Move(opponent, o.x > r.x ? 1 : -1, 0);
    }
    if (o.y == r.y) {
      out[3] = Move(opponent, 0, 1);
      out[4] = Move(opponent, 0, -1);
    } else {
      out[3] = out[4] = Move(opponent, 0, o.y > r.y ? 1 : -1);
    }
    return out;
  }

  // d: the number of cells along beam `b` to the first wall, obstacle or
  // opponent (LaserTag::LaserRange).
  uint8_t BeamCells(int robot, int opponent, int b) const {
    const Cell r = grid_.cell(robot);
    int d = 1;
    while (true) {
      const int at = grid_.At(r.x + kDx[b] * d, r.y + kDy[b] * d);
      if (at < 0 || at == opponent) return static_cast<uint8_t>(d);
      ++d;
    }
  }

  int Observe(int robot, int opponent, pomcpe::Rng& rng) const {
    if (robot == opponent) return opponent_here_;
    int o = 0;
    for (int b = 0; b < kBeams; ++b) {
      const std::vector<double>& cdf = cdf_[b >= 4][cells_[robot][opponent][b]];
      const double u = rng.UniformDouble();
      int reading = 0;
      while (u >= cdf[reading]) ++reading;
      o += reading * place_[b];
    }
    return o;
  }

  Grid grid_;
  std::optional<int> robot_start_;
  int place_[kBeams] = {};
  int radix_[kBeams] = {};
  int opponent_here_ = 0;
  std::vector<double> cdf_[2][kColumns + 1];
  std::array<std::array<int, 5>, kCells> moves_{};
  std::array<std::array<std::array<int, 5>, kCells>, kCells> escapes_{};
  std::array<std::array<std::array<uint8_t, kBeams>, kCells>, kCells> cells_{};
};

absl::StatusOr<std::unique_ptr<pomcpe::Model>> MakeLaserTag(const pomcpe::DomainParams& params) {
  double sigma;
  if (!absl::SimpleAtod(params.at("noise_sigma"), &sigma) || !(sigma > 0 && sigma <= 100)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "noise_sigma must be a number in (0, 100], got \"", params.at("noise_sigma"), "\""));
  }
  uint64_t seed;
  if (!absl::SimpleAtoi(params.at("obstacle_seed"), &seed)) {
    return absl::InvalidArgumentError(
        absl::StrCat("obstacle_seed must be an integer >= 0, got \"",
                     params.at("obstacle_seed"), "\""));
  }
  Grid grid = seed == 0 ? DefaultGrid() : RandomGrid(seed);
  std::optional<int> robot_start;
  const std::string& start = params.at("robot_start");
  if (start != "random") {
    const std::vector<std::string> xy = absl::StrSplit(start, ':');
    int x, y;
    if (xy.size() != 2 || !absl::SimpleAtoi(xy[0], &x) || !absl::SimpleAtoi(xy[1], &y) ||
        grid.At(x, y) < 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "robot_start must be \"random\" or a free cell COLUMN:ROW (column 0-10 from the "
          "west, row 0-6 from the south, not an obstacle), got \"", start, "\""));
    }
    robot_start = grid.At(x, y);
  }
  return std::make_unique<LaserTag>(std::move(grid), sigma, robot_start);
}

void RegisterLaserTag(pomcpe::DomainRegistrar& registrar) {
  registrar.Add({"laser_tag",
                 "LaserTag (Somani, Ye, Hsu & Lee 2013; DESPOT's code): Tag on a 7 x 11 grid "
                 "with 8 obstacles, seen only through an 8-beam noisy laser; 4 830 states, "
                 "59 290 001 observations",
                 {{"noise_sigma", "2.5",
                   "standard deviation of the laser's range noise, in cells, a number in "
                   "(0, 100]"},
                  {"obstacle_seed", "0",
                   "0 for the fixed layout, N > 0 for 8 obstacles drawn at random from N (a "
                   "connected map), an integer >= 0"},
                  {"robot_start", "random",
                   "\"random\" (uniform, unknown to the planner) or the known start cell "
                   "COLUMN:ROW, e.g. 0:0"}},
                 MakeLaserTag});
}

}  // namespace

POMCPE_DOMAIN_PLUGIN(RegisterLaserTag)
