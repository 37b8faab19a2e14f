// Copyright 2026 The pomcpe Authors.
//
// The corridor family's table (models/corridors/optima.tsv, written by
// scripts/corridors): one row per file with its length, sensor accuracy,
// horizon and exact optimum. Header-only; a test that includes it defines
// POMCPE_MODELS_DIR.

#ifndef POMCPE_TESTS_CORRIDOR_OPTIMA_H_
#define POMCPE_TESTS_CORRIDOR_OPTIMA_H_

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pomcpe {
namespace testing_corridors {

struct Corridor {
  std::string file;
  int length = 0;
  double accuracy = 0.0;
  int horizon = 0;
  double optimum = 0.0;
};

inline std::string CorridorPath(const std::string& file) {
  return std::string(POMCPE_MODELS_DIR) + "/corridors/" + file;
}

// Every row; empty if the table cannot be read (the caller asserts its size).
inline std::vector<Corridor> ReadOptima() {
  std::ifstream in(CorridorPath("optima.tsv"));
  std::vector<Corridor> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Corridor c;
    fields >> c.file >> c.length >> c.accuracy >> c.horizon >> c.optimum;
    out.push_back(c);
  }
  return out;
}

}  // namespace testing_corridors
}  // namespace pomcpe

#endif  // POMCPE_TESTS_CORRIDOR_OPTIMA_H_
