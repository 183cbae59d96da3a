// m3po verify, run as a user would.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/run_command.h"

namespace m3po::testing {
namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(VerifyCommandTest, JsonRowsHaveTheContractKeys) {
  const CommandResult r = RunM3po("verify --theorem 5 --form series --instances 50 --seed 3 --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  for (const char* key : {"\"theorem\": \"5\"", "\"form\": \"series\"", "\"convention\": \"paper\"",
                          "\"checked\": 50", "\"max_ratio\": ", "\"violations\": 0", "\"seed\": 3"}) {
    EXPECT_TRUE(Contains(r.out, key)) << key << " not in " << r.out;
  }
}

TEST(VerifyCommandTest, AdversarialSearchWritesACounterexampleThatReloads) {
  const std::string dir = ::testing::TempDir() + "/m3po_verify_cli";
  std::filesystem::remove_all(dir);
  const CommandResult r = RunM3po("verify --theorem 6 --form published --search adversarial "
                                  "--instances 200 --seed 2 --convention standard --out " + dir);
  ASSERT_EQ(0, r.exit_code) << r.err;
  const std::string file = dir + "/theorem-6-published-standard.json";
  EXPECT_TRUE(Contains(r.out, file)) << r.out;
  ASSERT_TRUE(std::filesystem::exists(file)) << r.out;
  const CommandResult again = RunM3po("verify --instance " + file + " --theorem 6 --json");
  ASSERT_EQ(0, again.exit_code) << again.err;
  EXPECT_TRUE(Contains(again.out, "\"convention\": \"standard\"")) << again.out;
  EXPECT_TRUE(Contains(again.out, "\"form\": \"published\", \"convention\": \"standard\", \"checked\": 1")) << again.out;
  EXPECT_TRUE(Contains(again.out, "\"violations\": 1")) << again.out;
  std::filesystem::remove_all(dir);
}

TEST(VerifyCommandTest, RechecksASavedCounterexampleAsATable) {
  const CommandResult r = RunM3po(std::string("verify --instance ") + M3PO_TEST_DATA_DIR +
                                  "/counterexamples/theorem-6-published-shifted-reward.json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "eps_r = 0.3")) << r.out;
  EXPECT_TRUE(Contains(r.out, "YES")) << r.out;
}

TEST(VerifyCommandTest, DepthAwareRowsHaveNoPublishedForm) {
  const CommandResult r = RunM3po("verify --theorem depth --instances 40 --seed 3 --json");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "\"theorem\": \"depth\", \"form\": \"series\"")) << r.out;
  EXPECT_TRUE(Contains(r.out, "\"theorem\": \"depth\", \"form\": \"tight\"")) << r.out;
  EXPECT_FALSE(Contains(r.out, "\"form\": \"published\"")) << r.out;
  EXPECT_FALSE(Contains(r.out, "\"violations\": 1")) << r.out;
  const CommandResult bad = RunM3po("verify --theorem depth-per-step --form published");
  EXPECT_NE(0, bad.exit_code);
  EXPECT_TRUE(Contains(bad.err, "no published form")) << bad.err;
}

TEST(VerifyCommandTest, RechecksTheDepthCounterexampleWithItsPairErrors) {
  const CommandResult r = RunM3po(std::string("verify --instance ") + M3PO_TEST_DATA_DIR +
                                  "/counterexamples/depth-state-marginal-paper.json --theorem depth");
  ASSERT_EQ(0, r.exit_code) << r.err;
  EXPECT_TRUE(Contains(r.out, "saved for theorem depth series at ratio 0.5")) << r.out;
  EXPECT_TRUE(Contains(r.out, "E_1..E_k = 1, 1, 1")) << r.out;
  EXPECT_FALSE(Contains(r.out, "YES")) << r.out;
}

TEST(VerifyCommandTest, BadInputExitsNonZeroWithAMessage) {
  CommandResult r = RunM3po("verify --convention usual");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "convention must be one of paper, standard")) << r.err;
  r = RunM3po("verify --instances 0");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "instances must be in [1, 10000000], got 0")) << r.err;
  r = RunM3po("verify --instances 1000000000000");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "instances must be in [1, 10000000]")) << r.err;
  r = RunM3po("verify --search adversarial --budget-seconds 1e9");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "budget_seconds must be in [0, 86400]")) << r.err;
  r = RunM3po("verify --seed -1 --instances 1");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "option '--seed': '-1' is not a decimal integer in [0, 2^64)")) << r.err;
  r = RunM3po("verify --instances 2 --out ''");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "--out must name a directory")) << r.err;
  r = RunM3po("verify --instance /dev/zero");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "cannot open instance file /dev/zero: not a regular file")) << r.err;
  r = RunM3po("verify --instance /nonexistent.json");
  EXPECT_NE(0, r.exit_code);
  EXPECT_TRUE(Contains(r.err, "/nonexistent.json")) << r.err;
  r = RunM3po("verify --theorem 8");
  EXPECT_NE(0, r.exit_code);
}

}  // namespace
}  // namespace m3po::testing
