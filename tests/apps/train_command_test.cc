#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/read_file.h"
#include "support/run_command.h"

namespace {

using m3po::testing::RunM3po;

std::string Dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/train_command_test_" + name;
  std::filesystem::remove_all(d);
  return d;
}

const char* kTiny =
    "--env point-mass --epochs 2 --steps-per-epoch 100 --random-steps 50 --batch-size 16 "
    "--policy-hidden 16 --encoder-hidden 4 --history-length 4 --eval-every 100 --eval-episodes 2 "
    "--policy-updates-per-step 1 --rollouts-per-step 2 --rollout-every 50 --model-train-every 50 "
    "--model-hidden 16 --ensemble-size 2 --elites 1 --model-max-epochs 2 --threads 1";

TEST(TrainCommandTest, TrainsWritesTheRunDirectoryAndResumes) {
  const std::string d = Dir("run");
  const auto r = RunM3po(std::string("train --algo m3po ") + kTiny + " --seed 3 --out " + d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seed 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(d + "/progress.csv"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("epoch 1/2"), std::string::npos);  // No status line: stdout is not a terminal.
  const std::string csv = m3po::testing::ReadFile(d + "/progress.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(m3po::testing::ReadFile(d + "/config.ini").find("seed = 3"), std::string::npos);
  // The finished run resumes to nothing more and keeps its log.
  const auto again = RunM3po("train --resume " + d);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(m3po::testing::ReadFile(d + "/progress.csv"), csv);
  // The thread count is the one setting a resume may change (results do not depend on it).
  EXPECT_EQ(RunM3po("train --resume " + d + " --threads 2").exit_code, 0);
  const auto seed = RunM3po("train --resume " + d + " --seed 4");
  EXPECT_NE(seed.exit_code, 0);
  EXPECT_NE(seed.err.find("drop --seed"), std::string::npos) << seed.err;
  const auto bad = RunM3po("train --resume " + d + " --threads two");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--threads"), std::string::npos) << bad.err;
  // A config file is read, and flags override it.
  const std::string d2 = Dir("config");
  std::ofstream(d + "/over.ini") << "seed = 9\nepochs = 1\n";
  const auto c = RunM3po(std::string("train --algo pearl ") + kTiny + " --config " + d + "/over.ini --out " + d2);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::string ini = m3po::testing::ReadFile(d2 + "/config.ini");
  EXPECT_NE(ini.find("seed = 9"), std::string::npos);     // From the file.
  EXPECT_NE(ini.find("\nepochs = 2\n"), std::string::npos);  // The flag wins over the file's 1.
}

// Defaults in help are the shortest text that reads back as the default
// (not 0.050000000000000003), and the automatic entropy target says so.
TEST(TrainCommandTest, HelpShowsDefaultsInShortestForm) {
  const auto r = RunM3po("train --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Boost wraps long help lines; join them so a default split over lines still matches.
  std::string text;
  for (char c : r.out) {
    if (c == '\n') c = ' ';
    if (c == ' ' && !text.empty() && text.back() == ' ') continue;
    text += c;
  }
  for (const char* shown : {"[0.05]", "[0.99]", "[0.0003]", "[0.005]", "[0.1]", "[0.2]", "[auto (-|A|)]"}) {
    EXPECT_NE(text.find(shown), std::string::npos) << shown << " in\n" << r.out;
  }
  for (const char* long_form : {"0.050000000000000003", "0.98999999999999999", "0.00029999999999999997", "-1000000000"}) {
    EXPECT_EQ(text.find(long_form), std::string::npos) << long_form;
  }
}

TEST(TrainCommandTest, BadInputExitsNonZeroNamingTheProblem) {
  auto r = RunM3po("train --env point-mass --algo grbal --out " + Dir("bad1"));  // l2a exists; grbal does not.
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("algo"), std::string::npos) << r.err;
  r = RunM3po("train --env point-mass --k-schedule linear:5,1,0,10 --out " + Dir("bad2"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("x <= y"), std::string::npos) << r.err;
  r = RunM3po("train --env point-mass --k-schedule bound:theorem=5 --out " + Dir("bad3"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("must be 3, 7 or depth"), std::string::npos) << r.err;
  r = RunM3po("train --env point-mass --epochs many --out " + Dir("bad4"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("epochs"), std::string::npos) << r.err;
  r = RunM3po("train --resume " + Dir("nothing"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("checkpoint"), std::string::npos) << r.err;
  const std::string d = Dir("badini");
  std::filesystem::create_directories(d);
  std::ofstream(d + "/x.ini") << "# ok\nbatch-size = 0.5\n";
  r = RunM3po("train --config " + d + "/x.ini --out " + d + "/run");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("x.ini:2"), std::string::npos) << r.err;
  r = RunM3po("train --algo m3po");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

// Absurd sizes, broken lists, CR-only configs and foreign folders fail at once
// with the parameter named, before anything is allocated or written.
TEST(TrainCommandTest, HostileSettingsAreRefusedQuicklyNamingThem) {
  const struct {
    std::string flags;
    std::string named;
  } cases[] = {
      {"--latent-size 2147483647", "TrainerSettings.latent_size must be in [1, 1024], got 2147483647"},
      {"--ensemble-size 1000000", "TrainerSettings.ensemble_size must be in [1, 100]"},
      {"--eval-episodes 5000000", "TrainerSettings.eval_episodes must be in [1, 1000]"},
      {"--epochs 100000 --steps-per-epoch 100000", "epochs * steps_per_epoch must be at most 10000000"},
      {"--policy-hidden 64,", "--policy-hidden = '64,': item 2 is empty"},
      {"--encoder-product-hidden 8,,8", "--encoder-product-hidden = '8,,8': item 2 is empty"},
      {"--config /dev/zero", "/dev/zero"},
      {"--config /tmp", "/tmp"},
  };
  for (const auto& c : cases) {
    const std::string d = Dir("hostile");
    const auto start = std::chrono::steady_clock::now();
    const auto r = RunM3po("train --env point-mass " + c.flags + " --out " + d);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0) << c.flags;
    EXPECT_EQ(r.exit_code, 1) << c.flags;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << c.flags << ": " << r.err;
    EXPECT_EQ(r.err.find("matrix"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d)) << c.flags;
  }
  // A CR-only config was one long comment line, so its settings were silently dropped.
  const std::string d = Dir("cr");
  std::filesystem::create_directories(d);
  std::ofstream(d + "/x.ini", std::ios::binary) << "# ok\rbatch-size = 0.5\r";
  const auto cr = RunM3po("train --config " + d + "/x.ini --out " + d + "/run");
  EXPECT_NE(cr.exit_code, 0);
  EXPECT_NE(cr.err.find("x.ini:2: batch-size = '0.5' is not a valid integer"), std::string::npos) << cr.err;
  // --out onto a folder of other files.
  const std::string mine = Dir("mine");
  std::filesystem::create_directories(mine);
  std::ofstream(mine + "/notes.txt") << "mine";
  const auto foreign = RunM3po(std::string("train ") + kTiny + " --out " + mine);
  EXPECT_NE(foreign.exit_code, 0);
  EXPECT_NE(foreign.err.find("holds 'notes.txt', which no run writes"), std::string::npos) << foreign.err;
  EXPECT_FALSE(std::filesystem::exists(mine + "/config.ini"));
  // The limits are in the help.
  const auto help = RunM3po("train --help");
  EXPECT_NE(help.out.find("ensemble-size, elites <= 100"), std::string::npos) << help.out;
}

}  // namespace
