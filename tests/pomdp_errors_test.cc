// Copyright 2026 The pomcpe Authors.
//
// Malformed files, one test each: every one is INVALID_ARGUMENT naming the
// line and column of the token at fault and what was expected there.

#include <string>

#include "absl/strings/str_cat.h"
#include "domains/pomdp_file/pomdp.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace pomcpe {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr char kPreamble[] =
    "discount: 0.9\n"       // line 1
    "values: reward\n"      // line 2
    "states: a b\n"         // line 3
    "actions: go\n"         // line 4
    "observations: o\n";    // line 5
constexpr char kBody[] =
    "T: go identity\n"      // line 6
    "O: go uniform\n";      // line 7

// Parses `text` and checks that it fails at line:column with `what` in the message.
void ExpectError(const std::string& text, int line, int column, const std::string& what,
                 const PomdpLimits& limits = PomdpLimits()) {
  absl::StatusOr<Pomdp> p = ParsePomdp(text, "m.pomdp", limits);
  ASSERT_FALSE(p.ok()) << "parsed: " << text;
  EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(p.status().message()), StartsWith(absl::StrCat("m.pomdp:", line, ":", column, ": ")));
  EXPECT_THAT(std::string(p.status().message()), HasSubstr(what));
}

TEST(PomdpErrors, TheValidBaseParses) {
  EXPECT_TRUE(ParsePomdp(std::string(kPreamble) + kBody, "m.pomdp").ok());
}

TEST(PomdpErrors, TruncatedEntryPointsAtTheEndOfFile) {
  ExpectError(std::string(kPreamble) + kBody + "T: go : a", 8, 10,
              "expected 2 probabilities for the row 'T: a : s', found 0 and then end of file");
}

TEST(PomdpErrors, RewardsBeyondWhatThePlannerCanSumAreRefused) {
  // Finite, but the reward range would be 2e308 = inf and c with it.
  ExpectError(std::string(kPreamble) + kBody + "R: go : a : * : * 1e308\n", 8, 19,
              "reward 1e+308 is beyond +-1e+100");
  ExpectError(std::string(kPreamble) + kBody + "R: go : a : * : * -1e101\n", 8, 19,
              "reward -1e+101 is beyond");
  ExpectError(std::string(kPreamble) + kBody + "R: go : a : b 2e200\n", 8, 15, "beyond");
  EXPECT_TRUE(ParsePomdp(std::string(kPreamble) + kBody + "R: go : a : * : * -1e100\n",
                         "m.pomdp").ok());
}

TEST(PomdpErrors, UnknownKeyword) {
  ExpectError(std::string(kPreamble) + kBody + "Q: go : a : b 1\n", 8, 1,
              "unknown keyword 'Q'");
  ExpectError("discount: 0.9\nhorizon: 10\n", 2, 1, "unknown keyword 'horizon'");
}

TEST(PomdpErrors, BadNumber) {
  ExpectError("discount: 1e999\n", 1, 11, "number 1e999 is out of range");
  ExpectError(std::string(kPreamble) + "T: go : a : b .5\n", 6, 15, "start with a digit");
}

TEST(PomdpErrors, RowNotSummingToOneNamesActionStateAndSum) {
  ExpectError(std::string(kPreamble) + "T: go identity\nT: go : b : a 0.5\nO: go uniform\n", 7, 1,
              "T(action go, state b, .) sums to 1.5 (must be 1 within 1e-05)");
  ExpectError(std::string(kPreamble) + "O: go uniform\n", 7, 1,
              "T(action go, state a, .) is never given");
}

TEST(PomdpErrors, NegativeProbability) {
  ExpectError(std::string(kPreamble) + "T: go : a : b -0.5\n", 6, 15,
              "a probability cannot carry a sign");
}

TEST(PomdpErrors, ProbabilityAboveOne) {
  ExpectError(std::string(kPreamble) + "T: go : a : b 1.5\n", 6, 15, "greater than 1");
}

TEST(PomdpErrors, IndexOutOfRange) {
  ExpectError(std::string(kPreamble) + "T: go : 2 : a 1\n", 6, 9,
              "state 2 is out of range: there are 2 states (0 to 1)");
  ExpectError(std::string(kPreamble) + "T: jump : a : a 1\n", 6, 4, "unknown action 'jump'");
}

TEST(PomdpErrors, DuplicateName) {
  ExpectError("discount: 0.9\nvalues: reward\nstates: a b a\n", 3, 13, "duplicate state name 'a'");
}

TEST(PomdpErrors, MissingSection) {
  ExpectError("values: reward\nstates: 2\nactions: 1\nobservations: 1\nT: 0 identity\n", 5, 1,
              "the preamble has no 'discount:'");
  ExpectError("discount: 0.9\nvalues: reward\nstates: 2\nactions: 1\nT: 0 identity\n", 5, 1,
              "a file without observations is an MDP");
}

TEST(PomdpErrors, GiantDeclaredSizeIsRefusedAtTheNumber) {
  ExpectError("discount: 0.9\nvalues: reward\nstates: 1000000000\n", 3, 9,
              "the number of states must be in [1, 1048576], got 1000000000");
  // Within each limit but too many rows together.
  ExpectError("discount: 0.9\nvalues: reward\nstates: 1000000\nactions: 10000\nobservations: 2\n",
              6, 1, "rows of T, more than the limit");
}

TEST(PomdpErrors, WildcardThatWouldHoldTooManyProbabilities) {
  PomdpLimits limits;
  limits.max_nonzeros = 1000;
  ExpectError("discount: 0.9\nvalues: reward\nstates: 100\nactions: 1\nobservations: 1\n"
              "T: 0 uniform\n",
              6, 1, "would hold more than 1000 non-zero probabilities", limits);
}

TEST(PomdpErrors, BinaryGarbage) {
  ExpectError(std::string("\x7f" "ELF\x02\x01\x01\x00", 8), 1, 1, "unexpected byte 0x7f");
  ExpectError(std::string(kPreamble) + "T: go \xff", 6, 7, "unexpected byte 0xff");
}

TEST(PomdpErrors, EmptyFile) {
  ExpectError("", 1, 1, "the preamble has no 'states:' (found end of file");
  ExpectError("# only a comment\n\n", 3, 1, "the preamble has no 'states:'");
}

TEST(PomdpErrors, TooManyAndTooFewMatrixEntries) {
  ExpectError(std::string(kPreamble) + "T: go\n1 0\n0 1\n1\nO: go uniform\n", 9, 1,
              "too many entries: the matrix 'T: a' (|S| x |S|) takes 4 probabilities");
  ExpectError(std::string(kPreamble) + "T: go\n1 0\n0\nO: go uniform\n", 9, 1,
              "expected 4 probabilities for the matrix 'T: a' (|S| x |S|), found 3");
}

TEST(PomdpErrors, MisplacedSpecialWords) {
  ExpectError(std::string(kPreamble) + "T: go : a identity\n", 6, 11, "'identity' is a whole matrix");
  ExpectError(std::string(kPreamble) + "T: go reset\n", 6, 7, "'reset' sets one row");
  ExpectError(std::string(kPreamble) + kBody + "O: go : a reset\n", 8, 11,
              "'reset' applies to transitions only");
  ExpectError("discount: 0.9\nvalues: reward\nstates: a b\nactions: go\nobservations: o\n"
              "start: a b\n",
              6, 10, "'start:' takes one state name");
}

TEST(PomdpErrors, OversizedTextIsRefusedBeforeParsing) {
  PomdpLimits limits;
  limits.max_file_bytes = 10;
  ExpectError(std::string(kPreamble) + kBody, 1, 1, "more than the limit of 10", limits);
}

TEST(PomdpErrors, DiscountOutOfRangeAndRMdpForm) {
  ExpectError("discount: 1.5\n", 1, 11, "discount must be in [0, 1]");
  ExpectError(std::string(kPreamble) + kBody + "R: go 1 2\n", 8, 7, "MDP form");
}

}  // namespace
}  // namespace pomcpe
