// Copyright 2026 The pomcpe Authors.
//
// tiger.95.pomdp's text for the tests that load it, or a variant of it with
// another discount (what a file that changed on disk, or an undiscounted
// model, looks like).

#ifndef POMCPE_TESTS_TIGER_FILE_H_
#define POMCPE_TESTS_TIGER_FILE_H_

#include <fstream>
#include <iterator>
#include <string>

namespace pomcpe {
namespace testing_files {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// tiger.95.pomdp (under POMCPE_MODELS_DIR) with `discount` in place of 0.95;
// empty if the file lost its discount line.
inline std::string TigerWithDiscount(const std::string& discount) {
  std::string text = ReadText(std::string(POMCPE_MODELS_DIR) + "/tiger.95.pomdp");
  const std::string line = "discount: 0.95";
  const size_t at = text.find(line);
  if (at == std::string::npos) return "";
  return text.replace(at, line.size(), "discount: " + discount);
}

}  // namespace testing_files
}  // namespace pomcpe

#endif  // POMCPE_TESTS_TIGER_FILE_H_
