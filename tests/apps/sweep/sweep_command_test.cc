// `m3po sweep` as a user runs it, with the fake trainer standing in for
// `m3po train` (--trainer), so the runs are real processes but fast.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "apps/sweep/run_status.h"
#include "common/csv.h"
#include "common/file_lock.h"
#include "common/number_format.h"
#include "support/run_command.h"
#include "sweep_test_util.h"

namespace m3po::sweep {
namespace {

using m3po::testing::RunM3po;
using m3po::testing::TempDir;

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string Fake() { return std::string(" --trainer ") + FAKE_TRAINER; }

TEST(SweepCliTest, PlanListsRunsAndStates) {
  TempDir dir;
  testing::WriteText(dir / "s.ini", testing::SmallSweep("0..2", 2));
  const auto r = RunM3po("sweep plan " + dir / "s.ini" + " --commands" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "6 runs from 1 envs x 2 algos x 1 k schedules (none for algos without a model) x 3 seeds, 2 epochs each")) << r.out;
  EXPECT_TRUE(Has(r.out, "   5  not-started point-mass__pearl__none__seed2")) << r.out;
  EXPECT_TRUE(Has(r.out, "train --env point-mass --algo m3po --k-schedule fixed:1 --seed 2 --epochs 2 "
                         "--steps-per-epoch 100 --epoch-ms 0 --out " + dir.path() + "/runs/point-mass__m3po__fixed-1__seed2"))
      << r.out;
  EXPECT_TRUE(Has(r.out, "train --env point-mass --algo pearl --seed 2 --epochs 2 --steps-per-epoch 100 --epoch-ms 0 --out " +
                             dir.path() + "/runs/point-mass__pearl__none__seed2"))
      << r.out;
  EXPECT_TRUE(Has(r.out, "finished 0, interrupted 0, not started 6, conflicts 0"));
}

TEST(SweepCliTest, BadFilesAndFlagsExitNonZeroNamingTheLine) {
  TempDir dir;
  testing::WriteText(dir / "bad.ini", "name = b\nout = o\n[grid]\nenvs = e\nalgos = m3po ppo\n");
  auto r = RunM3po("sweep plan " + dir / "bad.ini");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, dir / "bad.ini" + ":5: [grid] algos: 'ppo' is not one of m3po | m2po | pearl-rnn | pearl-vanilla | sac | mbpo")) << r.err;
  r = RunM3po("sweep plan " + dir / "missing.ini");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "missing.ini")) << r.err;
  testing::WriteText(dir / "s.ini", testing::SmallSweep("0", 1));
  r = RunM3po("sweep run " + dir / "s.ini" + " --backend cloud");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "--backend must be local or slurm")) << r.err;
  r = RunM3po("sweep run " + dir / "s.ini" + " --backend local --jobs 0" + Fake());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "jobs must be in [1, 256]")) << r.err;
  r = RunM3po("sweep run " + dir / "s.ini" + " --backend local --threads 1025" + Fake());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "threads must be in [0, 1024], got 1025")) << r.err;
  r = RunM3po("sweep run " + dir / "s.ini" + " --backend slurm --dry-run --threads 2" + Fake());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "--threads is for --backend local")) << r.err;
  r = RunM3po("sweep frobnicate " + dir / "s.ini");
  EXPECT_EQ(r.exit_code, 1);
  r = RunM3po("sweep");
  EXPECT_EQ(r.exit_code, 2);
  r = RunM3po("sweep run-task " + dir / "s.ini" + " --index 7" + Fake());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "--index must be in [0, 1]")) << r.err;
  r = RunM3po("sweep run-task " + dir / "s.ini" + " --run nope" + Fake());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "no run named 'nope'")) << r.err;
}

// With this m3po as the trainer, every run's settings are validated as
// `m3po train` validates them before anything runs.
TEST(SweepCliTest, BadTrainValuesFailAtPlanNamingTheLineAndKey) {
  TempDir dir;
  const std::string head = "name = b\nout = o\n[grid]\nenvs = point-mass\nalgos = m3po sac\nk_schedules = fixed:1\n"
                           "seeds = 0..3\nepochs = 2\n[train]\n";  // [train] starts on line 10.
  const struct {
    std::string train;
    std::string named;
  } cases[] = {
      {"steps-per-epoch = 10\nensemble-size = 1000000\n",
       "run point-mass__m3po__fixed-1__seed0 (and every seed of it): TrainerSettings.ensemble_size must be in [1, 100]"},
      {"steps-per-epoch = ten\n", ":10: [train] steps-per-epoch: steps-per-epoch = 'ten' is not a valid integer"},
      {"policy-hidden = 64,\n", ":10: [train] policy-hidden: policy-hidden = '64,'"},
      {"steps-per-epoch = 10\nfrobnicate = 1\n", ":11: [train] frobnicate: unknown setting 'frobnicate'"},
      {"gamma = 1\n", "TrainerSettings.gamma must be in [0, 1)"},
  };
  for (const auto& c : cases) {
    testing::WriteText(dir / "s.ini", head + c.train);
    for (const char* what : {"plan", "run"}) {
      const auto r = RunM3po(std::string("sweep ") + what + " " + dir / "s.ini" +
                             (std::string(what) == "run" ? " --backend local" : ""));
      EXPECT_EQ(r.exit_code, 1) << what << ": " << c.train;
      EXPECT_TRUE(Has(r.err, c.named)) << what << ": " << r.err;
      EXPECT_FALSE(std::filesystem::exists(dir / "o")) << what << " started runs";
    }
  }
  // An unknown environment fails at plan too, not in the first run.
  testing::WriteText(dir / "s.ini", "name = b\nout = o\n[grid]\nenvs = point-mas\nalgos = sac\nk_schedules = fixed:1\n"
                                    "seeds = 0\nepochs = 2\n");
  EXPECT_TRUE(Has(RunM3po("sweep plan " + dir / "s.ini").err, "unknown environment 'point-mas'"));
}

TEST(SweepCliTest, LocalRunThenCollect) {
  TempDir dir;
  testing::WriteText(dir / "s.ini", testing::SmallSweep("0 1", 3));
  auto r = RunM3po("sweep run " + dir / "s.ini" + " --backend local --jobs 2" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(Has(r.out, "done: 4 finished now, 0 already finished, 0 failed, 0 conflicts")) << r.out;
  r = RunM3po("sweep run " + dir / "s.ini" + " --backend local" + Fake());
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_TRUE(Has(r.out, "done: 0 finished now, 4 already finished")) << r.out;
  r = RunM3po("sweep plan " + dir / "s.ini" + Fake());
  EXPECT_TRUE(Has(r.out, "finished 4, interrupted 0, not started 0")) << r.out;
  r = RunM3po("sweep collect " + dir / "s.ini" + " --out " + dir / "c --no-plots" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "collected 12 rows from 4 of 4 runs")) << r.out;
  EXPECT_EQ(common::ReadCsv(dir / "c/progress.csv").rows.size(), 12u);
  // The summary table: returns 20 and 21 at 300 samples in both groups.
  EXPECT_TRUE(Has(r.out, "final results across seeds")) << r.out;
  EXPECT_TRUE(Has(r.out, "20.5   0.707107")) << r.out;
  EXPECT_TRUE(Has(r.out, "wrote " + dir / "c/summary.csv")) << r.out;
  // --last 3 averages each run's three evaluations (returns 10 * epoch + seed: 10 and 11).
  r = RunM3po("sweep collect " + dir / "s.ini" + " --out " + dir / "c3 --no-plots --last 3" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const common::CsvTable t = common::ReadCsv(dir / "c3/summary.csv");
  EXPECT_DOUBLE_EQ(t.Number(0, t.Column("last3_mean")), 10.5);
  r = RunM3po("sweep collect " + dir / "s.ini" + " --out " + dir / "c0 --no-plots --last 0" + Fake());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "--last: 0, expected at least 1")) << r.err;
}

TEST(SweepCliTest, RunTaskRunsOneRunByIndexOrName) {
  TempDir dir;
  testing::WriteText(dir / "s.ini", testing::SmallSweep("0 1", 2));
  auto r = RunM3po("sweep run-task " + dir / "s.ini" + " --index 1" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  r = RunM3po("sweep run-task " + dir / "s.ini" + " --run point-mass__pearl__none__seed1 --threads 2" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(ReadKeyValues(dir / "runs/point-mass__pearl__none__seed1/config.ini").at("threads"), "2");
  r = RunM3po("sweep plan " + dir / "s.ini" + Fake());
  EXPECT_TRUE(Has(r.out, "finished 2, interrupted 0, not started 2")) << r.out;
  EXPECT_TRUE(Has(r.out, "   1  finished    point-mass__m3po__fixed-1__seed1")) << r.out;
}

TEST(SweepCliTest, SlurmDryRunWritesTheScriptForUnfinishedRuns) {
  TempDir dir;
  testing::WriteText(dir / "s.ini", testing::SmallSweep("0 1", 2) + "[slurm]\nmem = 1G\n");
  ASSERT_EQ(RunM3po("sweep run-task " + dir / "s.ini" + " --index 0" + Fake()).exit_code, 0);
  const auto r = RunM3po("sweep run " + dir / "s.ini" + " --backend slurm --dry-run --root " + dir / "elsewhere" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "dry run: not submitted")) << r.out;
  // --root moved the output: run 0 is not finished there, so all four are submitted.
  const std::string script = m3po::testing::ReadFile(dir / "elsewhere/small.sbatch");
  EXPECT_TRUE(Has(script, "#SBATCH --array=0-3\n")) << script;
  EXPECT_TRUE(Has(script, "#SBATCH --mem=1G\n"));
  EXPECT_TRUE(Has(script, "--root " + dir / "elsewhere" + " --trainer " + FAKE_TRAINER)) << script;
  const auto r2 = RunM3po("sweep run " + dir / "s.ini" + " --backend slurm --dry-run" + Fake());
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(Has(m3po::testing::ReadFile(dir / "runs/small.sbatch"), "#SBATCH --array=1-3\n"));
  EXPECT_TRUE(Has(r2.out, "skip     point-mass__m3po__fixed-1__seed0 (finished)")) << r2.out;
  EXPECT_TRUE(Has(r2.out, "(3 array tasks of 4 runs; 1 finished)")) << r2.out;
  const auto r3 = RunM3po("sweep run " + dir / "s.ini" + " --backend slurm --sbatch /nonexistent/sbatch" + Fake());
  EXPECT_EQ(r3.exit_code, 1);
  EXPECT_TRUE(Has(r3.err, "/nonexistent/sbatch")) << r3.err;
}

// Without --trainer the plan knows every setting of a run, so a run folder
// whose config.ini differs from the sweep in any of them is not this run: it
// conflicts (naming the key and both values) rather than being resumed or
// skipped. Spellings of the same value do not differ, nor does threads.
TEST(SweepCliTest, RunFolderWithOtherSettingsConflicts) {
  TempDir dir;
  testing::WriteText(dir / "s.ini", "name = s\nout = runs\n[grid]\nenvs = point-mass\nalgos = m3po\n"
                                    "k_schedules = fixed:1\nseeds = 0\nepochs = 2\n[train]\n"
                                    "policy-updates-per-step = 3\ngamma = 0.99\n");
  const std::string run = dir / "runs/point-mass__m3po__fixed-1__seed0";
  const std::string same =
      "env = point-mass\nalgo = m3po\nk-schedule = fixed:1\nseed = 0\nepochs = 2\n"
      "gamma = 0.98999999999999999\n"  // An older build's spelling of 0.99.
      "target-entropy = -1000000000\n"  // An older build's spelling of auto.
      "threads = 2\n"                   // Results do not depend on it.
      "a-removed-setting = 1\n";        // Not this build's: not compared.
  testing::WriteText(run + "/config.ini", same + "policy-updates-per-step = 3\n");
  testing::WriteText(run + "/checkpoint.bin", "x");
  auto r = RunM3po("sweep plan " + dir / "s.ini");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "finished 0, interrupted 1, not started 0, conflicts 0")) << r.out;

  testing::WriteText(run + "/config.ini", same + "policy-updates-per-step = 4\nbatch-size = 0.5\n");
  r = RunM3po("sweep plan " + dir / "s.ini");
  EXPECT_TRUE(Has(r.out, "conflicts 1")) << r.out;
  EXPECT_TRUE(Has(r.out, "has batch-size = 0.5 (the sweep: 256), policy-updates-per-step = 4 (the sweep: 3)")) << r.out;
  r = RunM3po("sweep run " + dir / "s.ini" + " --backend local");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(Has(r.out, "conflict point-mass__m3po__fixed-1__seed0")) << r.out;
  r = RunM3po("sweep run " + dir / "s.ini" + " --backend slurm --dry-run");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.out, "conflict point-mass__m3po__fixed-1__seed0: ")) << r.out;
  EXPECT_TRUE(Has(r.err, "1 run folder(s) conflict with " + dir / "s.ini")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs/s.sbatch"));
  EXPECT_EQ(m3po::testing::ReadFile(run + "/checkpoint.bin"), "x");  // Not touched.
}

// A folder whose run.lock a trainer holds (here: this test) is running
// elsewhere: `plan` says so, `run` leaves it and exits 1 (it is not finished),
// and once the lock is let go the same command runs it.
TEST(SweepCliTest, ARunningFolderIsLeftToItsTrainer) {
  TempDir dir;
  testing::WriteText(dir / "s.ini", testing::SmallSweep("0", 2));
  const std::string run = dir / "runs/point-mass__m3po__fixed-1__seed0";
  std::filesystem::create_directories(run);
  {
    common::FileLock lock(run + "/run.lock");
    auto r = RunM3po("sweep plan " + dir / "s.ini" + Fake());
    EXPECT_TRUE(Has(r.out, "   0  running     point-mass__m3po__fixed-1__seed0  (a trainer is running in it now (process " +
                               std::to_string(::getpid()) + "); left to it; no progress rows yet)"))
        << r.out;
    EXPECT_TRUE(Has(r.out, "conflicts 0, running 1")) << r.out;
    r = RunM3po("sweep run " + dir / "s.ini" + " --backend local" + Fake());
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_TRUE(Has(r.out, "running  point-mass__m3po__fixed-1__seed0")) << r.out;
    EXPECT_TRUE(Has(r.out, "1 finished now, 0 already finished, 0 failed, 0 conflicts, 1 running elsewhere")) << r.out;
    r = RunM3po("sweep run " + dir / "s.ini" + " --backend slurm --dry-run" + Fake());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(Has(r.out, "running  point-mass__m3po__fixed-1__seed0")) << r.out;
    EXPECT_TRUE(Has(r.out, "all 2 runs of small are finished or running; nothing to submit")) << r.out;
  }
  const auto r = RunM3po("sweep run " + dir / "s.ini" + " --backend local" + Fake());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(Has(r.out, "done: 1 finished now, 1 already finished")) << r.out;
}

// Every committed sweep file plans (its settings validate), and resolves to
// the settings of the runs committed from it under results/, so that running a
// committed sweep again gives the committed runs. results/ mirrors the sweeps'
// output roots: results/NAME holds the runs of sweeps/NAME.ini and of every
// sweep whose root is a folder NAME (Q2 shares Q1's); failing both, of
// sweeps/NAME.ini without NAME's "-COMMIT" suffix (that build's runs of it).
// A results folder without a sweep holds a reproduce.sh and run folders whose
// logs `m3po plot curves` reads.
TEST(SweepCliTest, EveryCommittedSweepPlansAndMatchesItsCommittedResults) {
  namespace fs = std::filesystem;
  const fs::path source(M3PO_SOURCE_DIR);
  TempDir dir;
  std::map<std::string, std::set<fs::path>> sweeps_of_root;
  for (const auto& e : fs::directory_iterator(source / "sweeps")) {
    if (e.path().extension() != ".ini") continue;
    const auto r = RunM3po("sweep plan " + e.path().string() + " --root " + dir / "empty");
    EXPECT_EQ(r.exit_code, 0) << e.path() << ": " << r.err;
    sweeps_of_root[e.path().stem().string()].insert(e.path());
    sweeps_of_root[fs::path(LoadSweepFile(e.path().string()).out).filename().string()].insert(e.path());
  }
  EXPECT_GT(sweeps_of_root.size(), 20u);
  int results = 0;
  for (const auto& e : fs::directory_iterator(source / "results")) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    std::set<fs::path> sweeps = sweeps_of_root[name];
    if (sweeps.empty() && name.size() > 8 && name[name.size() - 8] == '-' &&
        name.find_first_not_of("0123456789abcdef", name.size() - 7) == std::string::npos) {
      for (const fs::path& p : sweeps_of_root[name.substr(0, name.size() - 8)]) sweeps.insert(p);
    }
    if (sweeps.empty()) {
      // Runs made outside the sweeps (a reference learner, examples/) say how: a reproduce.sh
      // beside run folders that each hold their log and settings.
      ASSERT_TRUE(fs::exists(e.path() / "reproduce.sh"))
          << "results/" << name << " has no sweep file in sweeps/ and no reproduce.sh";
      int runs = 0;
      for (const auto& run : fs::directory_iterator(e.path())) {
        if (!run.is_directory()) continue;
        ++runs;
        EXPECT_TRUE(fs::exists(run.path() / "progress.csv")) << run.path();
        EXPECT_TRUE(fs::exists(run.path() / "config.ini")) << run.path();
        const auto plot = RunM3po("plot curves --runs " + run.path().string() + " --out " + dir / "run.png");
        EXPECT_EQ(plot.exit_code, 0) << run.path() << ": " << plot.err;
      }
      EXPECT_GT(runs, 0) << "results/" << name;
      continue;
    }
    ++results;
    for (const fs::path& sweep : sweeps) {
      const auto r = RunM3po("sweep plan " + sweep.string() + " --root " + e.path().string());
      EXPECT_EQ(r.exit_code, 0) << sweep << ": " << r.err;
      EXPECT_TRUE(Has(r.out, ", conflicts 0,")) << sweep << " against results/" << name << ":\n" << r.out;
    }
  }
  EXPECT_GT(results, 20);
}

// A sweep stopped by SIGTERM stops its trainers, exits 130, and the same
// command then resumes the interrupted runs to the same progress.csv rows.
TEST(SweepCliTest, StoppedSweepResumes) {
  TempDir dir;
  testing::WriteText(dir / "s.ini", testing::SmallSweep("0", 20, 150));  // 3 s a run: the stop lands mid-run
  const std::string cmd = std::string(M3PO_BINARY_FOR_TESTS) + " sweep run " + dir / "s.ini" +
                          " --backend local --jobs 2 --grace 5" + Fake();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd + " >" + dir / "out.txt" + " 2>&1").c_str(), nullptr);
    ::_exit(127);
  }
  const std::string first = dir / "runs/point-mass__m3po__fixed-1__seed0/checkpoint.bin";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!std::filesystem::exists(first) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(std::filesystem::exists(first)) << m3po::testing::ReadFile(dir / "out.txt");
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << m3po::testing::ReadFile(dir / "out.txt");
  EXPECT_TRUE(Has(m3po::testing::ReadFile(dir / "out.txt"), "stopping 2 running trainer(s)"));
  auto plan = RunM3po("sweep plan " + dir / "s.ini" + Fake());
  EXPECT_TRUE(Has(plan.out, "interrupted")) << plan.out;
  EXPECT_TRUE(Has(plan.out, "killed by signal 15")) << plan.out;

  const auto r = RunM3po("sweep run " + dir / "s.ini" + " --backend local --jobs 2" + Fake());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(Has(r.out, "(resume)")) << r.out;
  for (const char* run : {"point-mass__m3po__fixed-1__seed0", "point-mass__pearl__none__seed0"}) {
    const common::CsvTable t = common::ReadCsv(dir / "runs/" + run + "/progress.csv");
    ASSERT_EQ(t.rows.size(), 20u) << run;
    for (int e = 0; e < 20; ++e) EXPECT_EQ(t.Number(e, t.Column("epoch")), e) << run;
  }
}

}  // namespace
}  // namespace m3po::sweep
