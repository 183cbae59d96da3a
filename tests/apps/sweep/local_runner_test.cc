#include "apps/sweep/local_runner.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <sstream>

#include "apps/sweep/run_status.h"
#include "common/csv.h"
#include "common/number_format.h"
#include "sweep_test_util.h"

namespace m3po::sweep {
namespace {

using m3po::testing::TempDir;

struct Fixture {
  TempDir dir;
  SweepFile sweep;
  std::vector<sweep::Run> runs;
  explicit Fixture(const std::string& text) {
    testing::WriteText(dir / "s.ini", text);
    sweep = LoadSweepFile(dir / "s.ini");
    runs = ExpandGrid(sweep);
  }
};

LocalSettings Settings(int jobs) {
  LocalSettings s;
  s.jobs = jobs;
  s.trainer = FAKE_TRAINER;
  return s;
}

// The epoch column of a run's progress.csv, in order.
std::vector<long> Epochs(const sweep::Run& r) {
  const common::CsvTable t = common::ReadCsv(r.dir + "/progress.csv");
  std::vector<long> e;
  for (size_t i = 0; i < t.rows.size(); ++i) e.push_back(static_cast<long>(t.Number(i, t.Column("epoch"))));
  return e;
}

TEST(LocalRunnerTest, RunsEveryRunInItsFolderThenSkipsThem) {
  Fixture f(testing::SmallSweep("0 1", 3));
  std::ostringstream log;
  const LocalReport r = RunLocal(f.sweep, f.runs, Settings(2), log);
  EXPECT_EQ(r.finished, 4) << log.str();
  EXPECT_EQ(r.failed, 0);
  EXPECT_TRUE(r.ok());
  for (const sweep::Run& run : f.runs) {
    EXPECT_EQ(Epochs(run), (std::vector<long>{0, 1, 2})) << run.name;
    EXPECT_TRUE(std::filesystem::exists(run.dir + "/sweep-done"));
    EXPECT_EQ(InspectRun(run, 3).state, RunState::kFinished);
    // The trainer's output went to the run's log, after the runner's header line.
    EXPECT_EQ(testing::CountLines(run.dir + "/train.log", "==== m3po sweep small"), 1);
    EXPECT_EQ(testing::CountLines(run.dir + "/train.log", "epoch 3/3"), 1);
  }
  std::ostringstream again;
  const LocalReport r2 = RunLocal(f.sweep, f.runs, Settings(2), again);
  EXPECT_EQ(r2.skipped, 4);
  EXPECT_EQ(r2.finished, 0);
  EXPECT_TRUE(r2.ok());
  EXPECT_EQ(testing::CountLines(f.runs[0].dir + "/train.log", "===="), 1);  // Not started again.
}

TEST(LocalRunnerTest, CrashedRunIsRecordedThenResumed) {
  Fixture f(testing::SmallSweep("0", 4));
  ::setenv("FAKE_TRAINER_EXIT_AFTER", "2", 1);
  std::ostringstream log;
  const LocalReport r = RunLocal(f.sweep, f.runs, Settings(1), log);
  ::unsetenv("FAKE_TRAINER_EXIT_AFTER");
  EXPECT_EQ(r.failed, 2) << log.str();
  EXPECT_FALSE(r.ok());
  EXPECT_NE(log.str().find("FAILED"), std::string::npos);
  for (const sweep::Run& run : f.runs) {
    const RunStatus st = InspectRun(run, 4);
    EXPECT_EQ(st.state, RunState::kInterrupted);
    EXPECT_EQ(st.failure.rfind("exit 3", 0), 0u) << st.failure;
  }
  std::ostringstream log2;
  const LocalReport r2 = RunLocal(f.sweep, f.runs, Settings(1), log2);
  EXPECT_EQ(r2.finished, 2) << log2.str();
  EXPECT_NE(log2.str().find("(resume)"), std::string::npos);
  for (const sweep::Run& run : f.runs) {
    // Resumed from epoch 2: every epoch once, in order.
    EXPECT_EQ(Epochs(run), (std::vector<long>{0, 1, 2, 3}));
    EXPECT_EQ(testing::CountLines(run.dir + "/train.log", "--resume"), 1);
    EXPECT_EQ(testing::CountLines(run.dir + "/train.log", "resumed at epoch 2"), 1);
    EXPECT_FALSE(std::filesystem::exists(run.dir + "/sweep-failed"));
    EXPECT_EQ(InspectRun(run, 4).state, RunState::kFinished);
  }
}

// --threads reaches every trainer, fresh (in place of the file's threads) or resumed.
TEST(LocalRunnerTest, ThreadsReachFreshAndResumedTrainers) {
  Fixture f(testing::SmallSweep("0", 4) + "threads = 1\n");
  LocalSettings s = Settings(1);
  s.threads = 3;
  ::setenv("FAKE_TRAINER_EXIT_AFTER", "2", 1);
  std::ostringstream log;
  RunLocal(f.sweep, f.runs, s, log);
  ::unsetenv("FAKE_TRAINER_EXIT_AFTER");
  s.threads = 2;
  std::ostringstream log2;
  EXPECT_EQ(RunLocal(f.sweep, f.runs, s, log2).finished, 2) << log2.str();
  for (const sweep::Run& run : f.runs) {
    const std::string train_log = run.dir + "/train.log";
    EXPECT_EQ(testing::CountLines(train_log, "--threads 3"), 1);
    EXPECT_EQ(testing::CountLines(train_log, "--threads 1"), 0);
    EXPECT_EQ(testing::CountLines(train_log, "--resume " + run.dir + " --threads 2"), 1);
    EXPECT_EQ(ReadKeyValues(run.dir + "/config.ini").at("threads"), "3");
    EXPECT_EQ(Epochs(run), (std::vector<long>{0, 1, 2, 3}));
  }
}

TEST(LocalRunnerTest, TrainerErrorsAreFailures) {
  // The fake trainer rejects a flag without a value; the runner reports it and goes on.
  Fixture f(testing::SmallSweep("0", 2));
  LocalSettings s = Settings(1);
  s.trainer = "/bin/false";
  std::ostringstream log;
  const LocalReport r = RunLocal(f.sweep, f.runs, s, log);
  EXPECT_EQ(r.failed, 2);
  EXPECT_EQ(m3po::testing::ReadFile(f.runs[0].dir + "/sweep-failed").rfind("exit 1", 0), 0u);
  EXPECT_EQ(InspectRun(f.runs[0], 2).state, RunState::kNotStarted);
}

TEST(LocalRunnerTest, ConflictingFoldersAreNotTouched) {
  Fixture f(testing::SmallSweep("0", 2));
  testing::WriteText(f.runs[0].dir + "/config.ini", "epochs = 9\n");
  std::ostringstream log;
  const LocalReport r = RunLocal(f.sweep, f.runs, Settings(1), log);
  EXPECT_EQ(r.conflicts, 1);
  EXPECT_EQ(r.finished, 1);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(std::filesystem::exists(f.runs[0].dir + "/progress.csv"));
}

TEST(LocalRunnerTest, SettingsAreValidated) {
  Fixture f(testing::SmallSweep("0", 2));
  std::ostringstream log;
  EXPECT_THROW(RunLocal(f.sweep, f.runs, Settings(0), log), std::invalid_argument);
  EXPECT_THROW(RunLocal(f.sweep, f.runs, Settings(257), log), std::invalid_argument);
  LocalSettings s = Settings(1);
  s.threads = -1;
  EXPECT_THROW(RunLocal(f.sweep, f.runs, s, log), std::invalid_argument);
  s.threads = 1025;
  EXPECT_THROW(RunLocal(f.sweep, f.runs, s, log), std::invalid_argument);
  s.threads = std::nullopt;
  s.trainer = f.dir / "missing";
  EXPECT_THROW(RunLocal(f.sweep, f.runs, s, log), std::runtime_error);
  EXPECT_FALSE(SelfExecutable().empty());
}

}  // namespace
}  // namespace m3po::sweep
