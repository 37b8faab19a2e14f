// Copyright 2026 The pomcpe Authors.
//
// One small file per grammar feature (tests/data/pomdp/), each parsed and
// its T, O, R and start compared entry by entry with what the file says.

#include <string>
#include <vector>

#include "domains/pomdp_file/pomdp.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using Matrix = std::vector<std::vector<double>>;

Pomdp Load(const std::string& file) {
  absl::StatusOr<Pomdp> p = ReadPomdpFile(std::string(POMCPE_TEST_DATA_DIR) + "/" + file);
  EXPECT_TRUE(p.ok()) << p.status();
  return p.ok() ? *std::move(p) : Pomdp();
}

// T(a, ., .) must equal `expected` (rows s, columns s').
void ExpectT(const Pomdp& p, int a, const Matrix& expected) {
  for (int s = 0; s < p.num_states; ++s) {
    for (int n = 0; n < p.num_states; ++n) {
      EXPECT_DOUBLE_EQ(p.T(a, s, n), expected[s][n]) << "T a=" << a << " s=" << s << " s'=" << n;
    }
  }
}

// O(a, ., .) must equal `expected` (rows s', columns o).
void ExpectO(const Pomdp& p, int a, const Matrix& expected) {
  for (int n = 0; n < p.num_states; ++n) {
    for (int o = 0; o < p.num_observations; ++o) {
      EXPECT_DOUBLE_EQ(p.O(a, n, o), expected[n][o]) << "O a=" << a << " s'=" << n << " o=" << o;
    }
  }
}

void ExpectStart(const Pomdp& p, const std::vector<double>& expected) {
  ASSERT_EQ(p.start.size(), expected.size());
  for (size_t s = 0; s < expected.size(); ++s) EXPECT_DOUBLE_EQ(p.start[s], expected[s]) << s;
}

TEST(PomdpGrammar, CountsAndSingleEntriesByNumber) {
  const Pomdp p = Load("counts.pomdp");
  EXPECT_EQ(p.num_states, 3);
  EXPECT_EQ(p.num_actions, 2);
  EXPECT_EQ(p.num_observations, 2);
  EXPECT_DOUBLE_EQ(p.discount, 0.9);
  EXPECT_TRUE(p.state_names.empty());
  EXPECT_EQ(p.StateName(2), "2");
  ExpectStart(p, {0.2, 0.3, 0.5});
  ExpectT(p, 0, {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}});
  ExpectT(p, 1, {{0.25, 0, 0.75}, {0, 1, 0}, {0, 0, 1}});
  ExpectO(p, 0, {{1, 0}, {0, 1}, {0.4, 0.6}});
  ExpectO(p, 1, {{0, 1}, {0, 1}, {1, 0}});
  for (int a = 0; a < 2; ++a)
    for (int s = 0; s < 3; ++s)
      for (int n = 0; n < 3; ++n)
        for (int o = 0; o < 2; ++o) {
          const double want = (a == 0 && s == 0 && n == 1 && o == 1)   ? 5
                              : (a == 1 && s == 2 && n == 2 && o == 0) ? -2.5
                                                                       : 0;
          EXPECT_DOUBLE_EQ(p.R(a, s, n, o), want) << a << s << n << o;
        }
}

TEST(PomdpGrammar, WildcardsEverywhereAndLaterEntriesOverride) {
  const Pomdp p = Load("wildcards.pomdp");
  ASSERT_EQ(p.state_names, (std::vector<std::string>{"left", "right"}));
  ExpectStart(p, {0.5, 0.5});  // no start: uniform
  ExpectT(p, 0, {{1, 0}, {0, 1}});
  ExpectT(p, 1, {{0.5, 0.5}, {0.5, 0.5}});
  ExpectO(p, 0, {{0.5, 0.5}, {0.5, 0.5}});
  ExpectO(p, 1, {{0.5, 0.5}, {0.1, 0.9}});
  for (int s = 0; s < 2; ++s)
    for (int n = 0; n < 2; ++n)
      for (int o = 0; o < 2; ++o) {
        EXPECT_DOUBLE_EQ(p.R(0, s, n, o), -1);
        const double move = s == 0 ? 3 : (n == 1 && o == 1 ? 10 : -1);
        EXPECT_DOUBLE_EQ(p.R(1, s, n, o), move) << s << n << o;
      }
}

TEST(PomdpGrammar, RowsUniformAndResetAndRewardRows) {
  const Pomdp p = Load("rows.pomdp");
  ExpectStart(p, {0, 1, 0});
  ExpectT(p, 0, {{0, 1, 0}, {0, 0, 1}, {0, 1, 0}});  // c resets to the start
  const double third = 1.0 / 3;
  ExpectT(p, 1, {{third, third, third}, {third, third, third}, {third, third, third}});
  ExpectO(p, 0, {{1, 0}, {0.2, 0.8}, {0.5, 0.5}});
  ExpectO(p, 1, {{0.7, 0.3}, {0.7, 0.3}, {0.7, 0.3}});
  EXPECT_DOUBLE_EQ(p.R(0, 1, 2, 0), 4);
  EXPECT_DOUBLE_EQ(p.R(0, 1, 2, 1), -4);
  EXPECT_DOUBLE_EQ(p.R(0, 1, 1, 1), 0);
  EXPECT_DOUBLE_EQ(p.R(1, 2, 0, 0), 0.5);
  EXPECT_DOUBLE_EQ(p.R(1, 0, 1, 1), 1.5);
}

TEST(PomdpGrammar, WholeMatricesIdentityAndUniform) {
  const Pomdp p = Load("matrices.pomdp");
  ExpectT(p, 0, {{1, 0}, {0, 1}});
  ExpectT(p, 1, {{0, 1}, {1, 0}});
  ExpectT(p, 2, {{0.5, 0.5}, {0.5, 0.5}});
  const double third = 1.0 / 3;
  ExpectO(p, 0, {{1, 0, 0}, {0, 0.5, 0.5}});
  ExpectO(p, 1, {{third, third, third}, {third, third, third}});
  ExpectO(p, 2, {{0.2, 0.3, 0.5}, {0.5, 0.3, 0.2}});
  for (int n = 0; n < 2; ++n)
    for (int o = 0; o < 3; ++o) {
      EXPECT_DOUBLE_EQ(p.R(1, 0, n, o), 1 + 3 * n + o);  // rows s', columns o
      EXPECT_DOUBLE_EQ(p.R(1, 1, n, o), 0);
    }
}

TEST(PomdpGrammar, StartIncludeExcludeNameAndUniform) {
  ExpectStart(Load("start_include.pomdp"), {0, 0.5, 0, 0.5});
  const double third = 1.0 / 3;
  ExpectStart(Load("start_exclude.pomdp"), {0, third, third, third});
  ExpectStart(Load("start_name.pomdp"), {0, 0, 1});
  ExpectStart(Load("start_uniform.pomdp"), {0.25, 0.25, 0.25, 0.25});
}

TEST(PomdpGrammar, CostsBecomeNegativeRewards) {
  const Pomdp p = Load("cost.pomdp");
  EXPECT_TRUE(p.values_are_costs);
  EXPECT_DOUBLE_EQ(p.discount, 0.5);
  EXPECT_DOUBLE_EQ(p.R(0, 0, 1, 0), -3);
  EXPECT_DOUBLE_EQ(p.R(0, 1, 0, 0), 2);
}

TEST(PomdpGrammar, EveryNumberFormOfTheScanner) {
  const Pomdp p = Load("numbers.pomdp");
  EXPECT_DOUBLE_EQ(p.discount, 0.95);
  ExpectStart(p, {1, 0, 0, 0});
  ExpectT(p, 0, {{0, 1, 0, 0}, {0, 0, 0.5, 0.5}, {0, 0, 1, 0}, {0, 0, 0, 1}});
  EXPECT_DOUBLE_EQ(p.R(0, 0, 1, 0), -12.5);
  EXPECT_DOUBLE_EQ(p.R(0, 1, 2, 0), 3);
  EXPECT_DOUBLE_EQ(p.R(0, 2, 2, 0), 7);
  EXPECT_DOUBLE_EQ(p.R(0, 3, 3, 0), -2);
}

TEST(PomdpGrammar, CrLfCommentsTightColonsAndEntriesAcrossLines) {
  const Pomdp p = Load("layout.pomdp");
  ASSERT_EQ(p.state_names, (std::vector<std::string>{"p", "q"}));
  ExpectT(p, 0, {{0, 1}, {0, 1}});
  ExpectO(p, 0, {{0.5, 0.5}, {0.5, 0.5}});
  EXPECT_DOUBLE_EQ(p.R(0, 0, 1, 1), 2);
  EXPECT_DOUBLE_EQ(p.R(0, 0, 1, 0), 0);
}

}  // namespace
}  // namespace pomcpe
