#include "apps/sweep/run_status.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <vector>

#include "sweep_test_util.h"
#include "common/file_io.h"
#include "common/file_lock.h"

namespace m3po::sweep {
namespace {

using m3po::testing::TempDir;
using testing::WriteText;

const char* kHeader = "samples,epoch,return_mean,return_std,eps_m,eps_pi,eps_m_prime,slope,k,seed,algo,env\n";

sweep::Run MakeRun(const TempDir& dir) {
  sweep::Run r;
  r.name = "e__m3po__fixed-1__seed4";
  r.env = "e";
  r.algo = "m3po";
  r.k_schedule = "fixed:1";
  r.seed = 4;
  r.dir = dir / r.name;
  return r;
}

std::string Config(int epochs, const std::string& algo = "m3po") {
  return "# resolved\nenv = e\nalgo = " + algo + "\nk-schedule = fixed:1\nseed = 4\nepochs = " +
         std::to_string(epochs) + "\nsteps-per-epoch = 100\n";
}

std::string Rows(int n) {
  std::string s = kHeader;
  for (int e = 0; e < n; ++e) {
    s += std::to_string((e + 1) * 100) + "," + std::to_string(e) + ",1,0,nan,nan,nan,nan,1,4,m3po,e\n";
  }
  return s;
}

// The folder `m3po train` leaves once it has checkpointed: a 3-epoch config,
// progress.csv with the given contents and a checkpoint.
void WriteCheckpointedRun(const sweep::Run& r, const std::string& progress) {
  WriteText(r.dir + "/config.ini", Config(3));
  WriteText(r.dir + "/progress.csv", progress);
  WriteText(r.dir + "/checkpoint.bin", "x");
}

TEST(RunStatusTest, MissingFolderIsNotStarted) {
  TempDir dir;
  const RunStatus st = InspectRun(MakeRun(dir), 3);
  EXPECT_EQ(st.state, RunState::kNotStarted);
  EXPECT_EQ(st.rows, 0);
}

TEST(RunStatusTest, CheckpointWithoutEndIsInterrupted) {
  TempDir dir;
  const sweep::Run r = MakeRun(dir);
  WriteCheckpointedRun(r, Rows(2));
  WriteText(r.dir + "/sweep-failed", "killed by signal 15 at now\n");
  const RunStatus st = InspectRun(r, 3);
  EXPECT_EQ(st.state, RunState::kInterrupted);
  EXPECT_EQ(st.rows, 2);
  EXPECT_EQ(st.last_epoch, 1);
  EXPECT_EQ(st.last_samples, 200);
  EXPECT_EQ(st.failure, "killed by signal 15 at now");
  EXPECT_NE(st.detail.find("last attempt: killed by signal 15"), std::string::npos) << st.detail;
}

TEST(RunStatusTest, ConfigWithoutCheckpointIsNotStarted) {
  TempDir dir;
  const sweep::Run r = MakeRun(dir);
  WriteText(r.dir + "/config.ini", Config(3));
  EXPECT_EQ(InspectRun(r, 3).state, RunState::kNotStarted);
}

TEST(RunStatusTest, DoneMarkerIsFinished) {
  TempDir dir;
  const sweep::Run r = MakeRun(dir);
  WriteCheckpointedRun(r, Rows(1));  // eval_every may not divide the budget
  WriteText(r.dir + "/sweep-done", "finished\n");
  EXPECT_EQ(InspectRun(r, 3).state, RunState::kFinished);
}

TEST(RunStatusTest, LastRowAtTheBudgetIsFinishedWithoutMarker) {
  TempDir dir;
  const sweep::Run r = MakeRun(dir);
  WriteCheckpointedRun(r, Rows(3));
  const RunStatus st = InspectRun(r, 3);
  EXPECT_EQ(st.state, RunState::kFinished);
  EXPECT_NE(st.detail.find("finished by the last row"), std::string::npos);
}

TEST(RunStatusTest, OtherBudgetOrGridPointConflicts) {
  TempDir dir;
  const sweep::Run r = MakeRun(dir);
  WriteText(r.dir + "/config.ini", Config(3));
  const RunStatus st = InspectRun(r, 5);
  EXPECT_EQ(st.state, RunState::kConflict);
  EXPECT_NE(st.detail.find("epochs = 3, the sweep asks for 5"), std::string::npos) << st.detail;
  WriteText(r.dir + "/config.ini", Config(5, "pearl"));
  EXPECT_EQ(InspectRun(r, 5).state, RunState::kConflict);
}

// With the run's settings known, any of them at another value in config.ini
// (after the trainer's spelling) conflicts; threads and keys only one side has do not.
TEST(RunStatusTest, OtherSettingsConflictAfterTheTrainersSpelling) {
  TempDir dir;
  sweep::Run r = MakeRun(dir);
  r.settings = {{"env", "e"}, {"algo", "m3po"}, {"k-schedule", "fixed:1"}, {"seed", "4"}, {"epochs", "3"},
                {"steps-per-epoch", "100"}, {"gamma", "0.99"}, {"threads", "1"}, {"added-since", "7"}};
  r.spelling = [](const std::map<std::string, std::string>& kv) {
    std::map<std::string, std::string> out = kv;
    if (out.count("gamma") && out["gamma"] == "0.98999999999999999") out["gamma"] = "0.99";
    return out;
  };
  WriteCheckpointedRun(r, Rows(1));
  WriteText(r.dir + "/config.ini", Config(3) + "gamma = 0.98999999999999999\nthreads = 2\nremoved-since = 1\n");
  EXPECT_EQ(InspectRun(r, 3).state, RunState::kInterrupted);
  WriteText(r.dir + "/config.ini", Config(3) + "gamma = 0.9\n");
  RunStatus st = InspectRun(r, 3);
  EXPECT_EQ(st.state, RunState::kConflict);
  EXPECT_NE(st.detail.find("has gamma = 0.9 (the sweep: 0.99) (use another out folder"), std::string::npos) << st.detail;
  r.spelling = nullptr;  // As written: the long spelling is then another value.
  WriteText(r.dir + "/config.ini", Config(3) + "gamma = 0.98999999999999999\n");
  EXPECT_EQ(InspectRun(r, 3).state, RunState::kConflict);
  r.settings.clear();  // Another build's trainer: only the grid's keys are checked.
  EXPECT_EQ(InspectRun(r, 3).state, RunState::kInterrupted);
}

// More than three differences are counted, not all listed.
TEST(RunStatusTest, ManyDifferencesAreSummarised) {
  TempDir dir;
  sweep::Run r = MakeRun(dir);
  for (const char* key : {"a", "b", "c", "d", "e-key"}) r.settings[key] = "1";
  WriteText(r.dir + "/config.ini", Config(3) + "a = 2\nb = 2\nc = 2\nd = 2\ne-key = 2\n");
  const RunStatus st = InspectRun(r, 3);
  EXPECT_EQ(st.state, RunState::kConflict);
  EXPECT_NE(st.detail.find("a = 2 (the sweep: 1), b = 2 (the sweep: 1), c = 2 (the sweep: 1) and 2 more"),
            std::string::npos)
      << st.detail;
}

// A folder whose run.lock is held is running, whatever else it holds (here a
// config.ini of another budget), and its detail says how far it has got.
TEST(RunStatusTest, AHeldLockIsRunningWithItsProgress) {
  TempDir dir;
  const sweep::Run r = MakeRun(dir);
  WriteCheckpointedRun(r, Rows(2));
  EXPECT_EQ(InspectRun(r, 3).state, RunState::kInterrupted);
  common::FileLock lock(r.dir + "/run.lock");
  const RunStatus st = InspectRun(r, 5);
  EXPECT_EQ(st.state, RunState::kRunning);
  EXPECT_EQ(st.rows, 2);
  EXPECT_NE(st.detail.find("left to it; progress.csv: 2 rows, last at epoch 1, samples 200"), std::string::npos)
      << st.detail;
}

// One run in each state: the two to start come back in the sweep's order
// (the interrupted one to resume), the three left each get their line.
TEST(RunStatusTest, TriageSortsTheRunsAndNamesTheOnesItLeaves) {
  TempDir dir;
  std::vector<sweep::Run> runs(5, MakeRun(dir));
  const char* names[] = {"done", "fresh", "conflict", "held", "interrupted"};
  for (int i = 0; i < 5; ++i) {
    runs[i].name = names[i];
    runs[i].index = i;
    runs[i].dir = dir / names[i];
  }
  WriteCheckpointedRun(runs[0], Rows(3));
  WriteText(runs[2].dir + "/config.ini", Config(5));
  WriteCheckpointedRun(runs[3], Rows(1));
  common::FileLock lock(runs[3].dir + "/run.lock");
  WriteCheckpointedRun(runs[4], Rows(1));
  std::ostringstream log;
  const Triage t = TriageRuns(runs, 3, log);
  EXPECT_EQ(t.finished, 1);
  EXPECT_EQ(t.conflicts, 1);
  EXPECT_EQ(t.running, 1);
  ASSERT_EQ(t.todo.size(), 2u);
  EXPECT_EQ(t.todo[0].run->name, "fresh");
  EXPECT_FALSE(t.todo[0].resume);
  EXPECT_EQ(t.todo[1].run->name, "interrupted");
  EXPECT_TRUE(t.todo[1].resume);
  EXPECT_EQ(log.str(),
            "skip     done (finished)\n"
            "conflict conflict: " + InspectRun(runs[2], 3).detail + "\n"
            "running  held: " + InspectRun(runs[3], 3).detail + "\n");
}

TEST(RunStatusTest, UnreadableProgressIsNotFinished) {
  TempDir dir;
  const sweep::Run r = MakeRun(dir);
  WriteCheckpointedRun(r, std::string(kHeader) + "1,2\n");
  const RunStatus st = InspectRun(r, 3);
  EXPECT_EQ(st.state, RunState::kInterrupted);
  EXPECT_NE(st.detail.find("progress.csv unreadable"), std::string::npos);
}

TEST(RunStatusTest, AtomicWriteReplacesAndLeavesNoTemporary) {
  TempDir dir;
  common::WriteFileAtomically(dir / "f", "one");
  common::WriteFileAtomically(dir / "f", "two");
  EXPECT_EQ(m3po::testing::ReadFile(dir / "f"), "two");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(common::WriteFileAtomically(dir / "no/such/dir/f", "x"), std::runtime_error);
}

TEST(RunStatusTest, ReadKeyValuesSkipsCommentsAndNormalisesKeys) {
  TempDir dir;
  WriteText(dir / "c.ini", "# c\nsteps_per_epoch = 7  # inline\n\nalgo=pearl\n");
  const auto kv = ReadKeyValues(dir / "c.ini");
  EXPECT_EQ(kv.at("steps-per-epoch"), "7");
  EXPECT_EQ(kv.at("algo"), "pearl");
  EXPECT_EQ(kv.size(), 2u);
}

}  // namespace
}  // namespace m3po::sweep
