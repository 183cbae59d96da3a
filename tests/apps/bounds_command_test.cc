// The bounds and choose-k commands, run as a user would.
#include <gtest/gtest.h>

#include <string>

#include "support/run_command.h"

namespace m3po::testing {
namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The number after "key": in one-line JSON output.
double NumberAfter(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1e300;
  return std::stod(json.substr(at + key.size() + 4));
}

// The number on the table row of `form` ("  series   46.41...").
double TableValue(const std::string& table, const std::string& form) {
  const size_t at = table.find("\n  " + form + " ");
  if (at == std::string::npos) return -1e300;
  return std::stod(table.substr(at + form.size() + 3));
}

TEST(BoundsCommandTest, JsonHasTheContractKeys) {
  const CommandResult r =
      RunM3po("bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m-prime 0.05 --form published --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  for (const char* key : {"\"theorem\": \"3\"", "\"form\": \"published\"", "\"gamma\": 0.9", "\"k\": 3",
                          "\"discrepancy\": 67.391"}) {
    EXPECT_TRUE(Contains(r.out, key)) << key << " not in " << r.out;
  }
  EXPECT_FALSE(Contains(r.out, "0.90000000000000002")) << r.out;  // The shortest round-trip form.
}

// 67.391 is above the trivial bound 2 r_max / (1 - gamma) = 20; the tight form never is, and is at
// it when every step is capped (eps_pi = eps_m' = 1).
TEST(BoundsCommandTest, FlagsEveryBoundAtOrAboveTheTrivialBoundAsVacuous) {
  const CommandResult r =
      RunM3po("bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m-prime 0.05 --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  for (const char* key : {"\"trivial_bound\": 20", "\"vacuous\": true", "\"published_vacuous\": true",
                          "\"tight_vacuous\": false"}) {
    EXPECT_TRUE(Contains(r.out, key)) << key << " not in " << r.out;
  }
  const CommandResult table = RunM3po("bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 1 --eps-m-prime 1 --form tight");
  ASSERT_EQ(0, table.exit_code) << table.err;
  EXPECT_TRUE(Contains(table.out, "trivial bound (2 r_max + eps_r) / (1 - gamma) = 20")) << table.out;
  EXPECT_TRUE(Contains(table.out, "vacuous")) << table.out;
  const CommandResult t7 = RunM3po(
      "choose-k --theorem 7 --gamma 0.9 --eps-pi 0.01 --eps-m-prime 0.01 --eps-r 1 --r-max 1 --k-max 5 --json");
  ASSERT_EQ(0, t7.exit_code) << t7.err;
  EXPECT_TRUE(Contains(t7.out, "\"trivial_bound\": 30")) << t7.out;  // (2 + 1) / 0.1
  EXPECT_TRUE(Contains(t7.out, "\"vacuous\": false")) << t7.out;
}

TEST(BoundsCommandTest, TableShowsAllForms) {
  const CommandResult r = RunM3po("bounds --theorem 2 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m 0.1");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "published")) << r.out;
  EXPECT_NEAR(82.417, TableValue(r.out, "published"), 1e-9) << r.out;
  EXPECT_NEAR(46.417, TableValue(r.out, "series"), 1e-9) << r.out;
  EXPECT_TRUE(Contains(r.out, "tight")) << r.out;
  // Every digit, as --json prints it: the table's text reads back as the JSON's double.
  const CommandResult json = RunM3po("bounds --theorem 2 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m 0.1 --form series --json");
  ASSERT_EQ(0, json.exit_code) << json.err;
  EXPECT_EQ(NumberAfter(json.out, "discrepancy"), TableValue(r.out, "series")) << r.out << json.out;
}

// MBPO Theorem 4.2 as printed: 2 r_max [g^(k+1) ep/(1-g)^2 + (g^k + 2) ep/(1-g)
// + k (em + 2 ep)/(1-g)] = 2 (13.122 + 5.458 + 15) = 67.16 here.
TEST(BoundsCommandTest, MbpoFourTwoMatchesThePrintedTheorem) {
  const CommandResult r =
      RunM3po("bounds --theorem mbpo-4.2 --gamma 0.9 --k 3 --eps-m 0.1 --eps-pi 0.2 --form published --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_NEAR(67.16, NumberAfter(r.out, "discrepancy"), 1e-9) << r.out;
}

// k = 1, eps_pi = 0, E_1 = 0.05: b_0 = 0 and b_t = 2 E_1 after, so
// C = 2 E_1 gamma / (1 - gamma) = 0.9 in both forms (no cap binds).
TEST(BoundsCommandTest, DepthAwareDiscrepancyByHand) {
  const CommandResult r = RunM3po("bounds --theorem depth --gamma 0.9 --k 1 --eps-pi 0 --eps-by-depth 0.05 --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "\"theorem\": \"depth\"")) << r.out;
  EXPECT_TRUE(Contains(r.out, "\"form\": \"series\"")) << r.out;
  EXPECT_TRUE(Contains(r.out, "\"eps_by_depth\": [0.05]")) << r.out;
  EXPECT_NEAR(0.9, NumberAfter(r.out, "series"), 1e-12) << r.out;
  EXPECT_NEAR(0.9, NumberAfter(r.out, "tight"), 1e-12) << r.out;
  EXPECT_TRUE(Contains(r.out, "\"unavailable\": {\"published\": \"the depth-aware discrepancy has no published form\"}"))
      << r.out;
  const CommandResult table = RunM3po("bounds --theorem depth-per-step --gamma 0.9 --k 2 --eps-pi 0.1 --eps-by-depth 0.01,0.02");
  ASSERT_EQ(0, table.exit_code) << table.err;
  EXPECT_TRUE(Contains(table.out, "eps_m'(1..2) = 0.01, 0.02")) << table.out;
  EXPECT_TRUE(Contains(table.out, "published  not evaluated: the depth-aware discrepancy has no published form"))
      << table.out;
}

// The per-step profile 0.02 d crosses eps_pi = 0.2 at d = 10; the series form
// stops extending once the new depth's excess passes the running average.
TEST(BoundsCommandTest, ChooseKDepthAwareIsInterior) {
  std::string profile;
  for (int d = 1; d <= 50; ++d) profile += (d > 1 ? "," : "") + std::to_string(0.02 * d);
  const CommandResult r = RunM3po("choose-k --theorem depth-per-step --gamma 0.9 --eps-pi 0.2 --eps-by-depth " +
                                  profile + " --k-max 50 --form series --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "\"k\": 13")) << r.out;
}

// Near gamma = 1 only the published form can be evaluated; the table shows
// it and says why the others are not.
TEST(BoundsCommandTest, WithoutFormShowsTheFormsThatCanBeEvaluated) {
  const CommandResult r = RunM3po("bounds --theorem 3 --gamma 0.999995 --k 3 --eps-pi 0.2 --eps-m-prime 0.1");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "published ")) << r.out;
  EXPECT_TRUE(Contains(r.out, "series     not evaluated: gamma must be <= 0.99999")) << r.out;
  EXPECT_TRUE(Contains(r.out, "tight      not evaluated: gamma must be <= 0.99999")) << r.out;
  const CommandResult one = RunM3po("bounds --theorem 3 --gamma 0.99999 --k 3 --eps-pi 0.2 --eps-m-prime 0.1 --form tight");
  EXPECT_EQ(0, one.exit_code) << one.err;  // the limit itself is allowed
}

TEST(BoundsCommandTest, ChooseKJson) {
  const CommandResult r =
      RunM3po("choose-k --theorem 3 --gamma 0.9 --eps-pi 0.3 --eps-m-prime 0.1 --k-max 50 --form series --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "\"k\": 50")) << r.out;
  EXPECT_TRUE(Contains(r.out, "\"discrepancy\": ")) << r.out;
  EXPECT_TRUE(Contains(r.out, "\"discrepancy_k1\": ")) << r.out;
}

// Every validation rule, through the CLI: non-zero exit, the parameter named,
// and no number printed.
TEST(BoundsCommandTest, BadInputsFailClearly) {
  const struct {
    const char* args;
    const char* names;
  } cases[] = {
      {"bounds --theorem 3 --gamma 1.0 --k 3 --eps-pi 0.2 --eps-m-prime 0.1", "gamma"},
      {"bounds --theorem 3 --gamma -0.5 --k 3 --eps-pi 0.2 --eps-m-prime 0.1", "gamma"},
      {"bounds --theorem 3 --gamma 0.9 --k 0 --eps-pi 0.2 --eps-m-prime 0.1", "k must"},
      {"bounds --theorem 3 --gamma 0.9 --k 2.5 --eps-pi 0.2 --eps-m-prime 0.1", "k"},
      {"bounds --theorem 2 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m 1.2", "eps_m"},
      {"bounds --theorem 2 --gamma 0.9 --k 3 --eps-pi -0.2 --eps-m 0.1", "eps_pi"},
      {"bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m-prime 7", "eps_m_prime"},
      {"bounds --theorem 6 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m 0.1 --eps-r -1", "eps_r"},
      {"bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m-prime 0.1 --r-max 0", "r_max"},
      {"bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 0.2", "--eps-m-prime is required"},
      {"bounds --theorem 2 --gamma 0.9 --eps-pi 0.2 --eps-m 0.1", "--k is required"},
      {"bounds --theorem 9 --gamma 0.9 --k 3 --eps-pi 0.2", "theorem must be one of"},
      {"bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m-prime 0.1 --form loose", "form must be"},
      {"bounds --gamma 0.9 --k 3 --eps-pi 0.2", "theorem"},
      {"choose-k --theorem 3 --gamma 0.9 --eps-pi 0.2 --eps-m-prime 0.1 --k-max 0", "k_max"},
      {"choose-k --theorem 3 --gamma 0.9 --eps-pi 0.2 --eps-m-prime 0.1", "k-max"},
      {"bounds --theorem depth --gamma 0.9 --k 3 --eps-pi 0.2", "--eps-by-depth is required for theorem depth"},
      {"bounds --theorem depth --gamma 0.9 --k 2 --eps-pi 0.2 --eps-by-depth 0.1,x", "--eps-by-depth: 'x'"},
      {"bounds --theorem depth --gamma 0.9 --k 2 --eps-pi 0.2 --eps-by-depth 0.1,", "--eps-by-depth"},
      {"bounds --theorem depth --gamma 0.9 --k 3 --eps-pi 0.2 --eps-by-depth 0.1,0.2", "at least k = 3"},
      {"bounds --theorem depth --gamma 0.9 --k 2 --eps-pi 0.2 --eps-by-depth 0.1,1.5", "eps_m_prime_by_depth[1]"},
      {"bounds --theorem depth --gamma 0.9 --k 2 --eps-pi 0.2 --eps-by-depth 0.1,0.2 --form published",
       "no published form"},
      {"bounds --theorem depth --gamma 0.9999999 --k 1 --eps-pi 0.2 --eps-by-depth 0.1", "gamma must be <="},
      {"bounds --theorem deep --gamma 0.9 --k 1 --eps-pi 0.2", "depth, depth-per-step"},
      {"choose-k --theorem depth --gamma 0.9 --eps-pi 0.2 --eps-by-depth 0.1,0.2 --k-max 3", "k_max = 3"},
      // Limits checked before any work, and the parser's own strictness.
      {"bounds --theorem 3 --gamma 0.9 --k 20000 --eps-pi 0.2 --eps-m-prime 0.1", "k must be an integer in [1, 10000]"},
      {"choose-k --theorem 3 --gamma 0.9 --eps-pi 0.2 --eps-m-prime 0.1 --k-max 2000000000",
       "k_max must be an integer in [1, 10000]"},
      {"bounds --theorem 3 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m-prime 0.1 stray", "too many positional options"},
      {"bounds --theo 3 --gamma 0.9 --k 3 --eps-pi 0.2 --eps-m-prime 0.1", "unrecognised option '--theo'"},
  };
  for (const auto& c : cases) {
    const CommandResult r = RunM3po(c.args);
    EXPECT_NE(0, r.exit_code) << c.args;
    EXPECT_TRUE(Contains(r.err, c.names)) << c.args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\nstdout: " << r.out;
  }
}

TEST(BoundsCommandTest, HelpListsEveryFlag) {
  const CommandResult top = RunM3po("--help");
  EXPECT_EQ(0, top.exit_code);
  EXPECT_TRUE(Contains(top.out, "bounds"));
  EXPECT_TRUE(Contains(top.out, "choose-k"));
  const CommandResult r = RunM3po("bounds --help");
  EXPECT_EQ(0, r.exit_code);
  for (const char* flag : {"--theorem", "--gamma", "--k", "--eps-m", "--eps-pi", "--eps-m-prime", "--eps-by-depth",
                           "--eps-r", "--r-max", "--form", "--json"}) {
    EXPECT_TRUE(Contains(r.out, flag)) << flag;
  }
  const CommandResult c = RunM3po("choose-k --help");
  EXPECT_TRUE(Contains(c.out, "--k-max"));
  EXPECT_TRUE(Contains(c.out, "(=tight)")) << c.out;  // the default is shown
}

}  // namespace
}  // namespace m3po::testing
