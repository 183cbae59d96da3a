// m3po estimate policy-age: a saved run's eps_pi by the collector's age, from the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "support/read_file.h"
#include "support/run_command.h"

namespace {

using m3po::testing::RunM3po;

const char* kTiny =
    "--env point-mass --epochs 2 --steps-per-epoch 100 --random-steps 50 --batch-size 16 "
    "--policy-hidden 16 --encoder-hidden 4 --history-length 4 --eval-every 100 --eval-episodes 1 "
    "--policy-updates-per-step 1 --rollouts-per-step 2 --rollout-every 50 --model-train-every 50 "
    "--model-hidden 16 --ensemble-size 2 --elites 1 --model-max-epochs 2 --threads 1 --seed 2";

std::string Names(const std::string& dir) {
  std::string names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names += e.path().filename().string() + " ";
  return names;
}

std::string Train(const std::string& algo) {
  const std::string d = ::testing::TempDir() + "/estimate_command_test_" + algo;
  std::filesystem::remove_all(d);
  const auto r = RunM3po("train --algo " + algo + " " + kTiny + " --out " + d);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return d;
}

TEST(EstimateCommandTest, PolicyAgeRowsFromASavedRunLeaveItUntouched) {
  const std::string d = Train("m3po");
  const std::string csv = m3po::testing::ReadFile(d + "/progress.csv"), names = Names(d);
  const auto r = RunM3po("estimate policy-age " + d + " --edges 10,100 --histories 64 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // uniform, [1, 10), [10, 100), [100, oldest], all: one JSON object per line.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;
  EXPECT_NE(r.out.find("{\"collector\": \"uniform\", \"range\": \"\", \"min_age\": 151, \"max_age\": 200, \"steps\": 50"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"range\": \"1-9\", \"min_age\": 1, \"max_age\": 9, \"steps\": 9, \"sampled\": 9"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"range\": \"100+\", \"min_age\": 100, \"max_age\": 150, \"steps\": 51"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("{\"collector\": \"all\", \"range\": \"\", \"min_age\": 1, \"max_age\": 200, \"steps\": 200, "
                       "\"sampled\": 64"),
            std::string::npos) << r.out;
  // Same seed, same rows; the run's folder is as it was (no file added, no log rewritten).
  EXPECT_EQ(RunM3po("estimate policy-age " + d + " --edges 10,100 --histories 64 --json").out, r.out);
  EXPECT_EQ(m3po::testing::ReadFile(d + "/progress.csv"), csv);
  EXPECT_EQ(Names(d), names);
  const auto table = RunM3po("estimate policy-age " + d);
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("by the collector's age in steps"), std::string::npos) << table.out;
}

TEST(EstimateCommandTest, BadInputIsRefusedByName) {
  const std::string d = Train("pearl");
  const auto pearl = RunM3po("estimate policy-age " + d);
  EXPECT_NE(pearl.exit_code, 0);
  EXPECT_NE(pearl.err.find("--algo pearl keeps no collection record"), std::string::npos) << pearl.err;
  const auto none = RunM3po("estimate policy-age " + d + "/missing");
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.err.find("missing: no checkpoint.bin"), std::string::npos) << none.err;
  for (const char* edges : {"10,5", "1", "10,x", "10,"}) {
    const auto bad = RunM3po("estimate policy-age " + d + " --edges " + edges);
    EXPECT_NE(bad.exit_code, 0) << edges;
    EXPECT_NE(bad.err.find("edges"), std::string::npos) << edges << ": " << bad.err;
  }
  EXPECT_NE(RunM3po("estimate").exit_code, 0);
  EXPECT_NE(RunM3po("estimate policy-ages " + d).err.find("unknown estimate action"), std::string::npos);
  const auto help = RunM3po("estimate policy-age --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--edges"), std::string::npos);
}

}  // namespace
