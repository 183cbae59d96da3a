#include "agent/trainer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "agent/algorithm.h"
#include "common/byte_io.h"
#include "tiny_trainer_settings.h"
#include "tests/support/read_file.h"

namespace m3po::agent {
namespace {

// progress.csv without the wall_time column (the only one that may differ
// between an uninterrupted and a resumed run).
std::string WithoutWallTime(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  int wall = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (wall < 0) {
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "wall_time") wall = static_cast<int>(i);
      }
    }
    for (size_t i = 0; i < cells.size(); ++i) {
      if (static_cast<int>(i) != wall) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

// A run small enough for a unit test that still exercises every part:
// random steps, model refits, rollouts, mixed batches, evaluations.
TrainerSettings Tiny(const std::string& algo) {
  TrainerSettings s = testing::TinyPointMass(algo);
  s.seed = 11;
  s.epochs = 3;
  s.steps_per_epoch = 120;
  s.random_steps = 60;
  s.eval_every = 60;
  s.eval_episodes = 2;
  s.rollout_every = 30;
  s.model_train_every = 60;
  return s;
}

std::string TempDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/trainer_test_" + name;
  std::filesystem::remove_all(d);
  return d;
}

// A run killed after epoch 1 (with a stray row of epoch 2 written) and
// resumed twice writes the same progress.csv as an uninterrupted one.
void ExpectResumedRunEqualsUninterrupted(const TrainerSettings& s, const std::string& name) {
  const std::string a = TempDir(name + "_a"), b = TempDir(name + "_b");
  {
    Trainer t(s, a);
    t.Run(nullptr);
    EXPECT_EQ(t.epoch(), 3);
    EXPECT_EQ(t.samples(), 360);
    if (FindAlgorithm(s.algo).model) {
      EXPECT_GT(t.d_model().NumSteps(), 0);
    } else {
      EXPECT_EQ(t.d_model().NumSteps(), 0);
    }
  }
  {
    Trainer t(s, b);
    t.Run(nullptr, 1);  // The process "dies" after epoch 1's checkpoint ...
  }
  {
    // ... and had written a row of epoch 2 before it died: the resume drops it.
    std::ofstream(b + "/progress.csv", std::ios::app) << "999,1,0,0,nan,nan,nan,nan,1,11,x,y\n";
    if (!s.eps_study.empty()) std::ofstream(b + "/estimates-study.csv", std::ios::app) << "999,1,0.1,std,joint\n";
    std::unique_ptr<Trainer> t = Trainer::Resume(b);
    EXPECT_EQ(t->epoch(), 1);
    t->Run(nullptr, 1);
  }
  {
    std::unique_ptr<Trainer> t = Trainer::Resume(b);
    EXPECT_EQ(t->epoch(), 2);
    t->Run(nullptr);
  }
  const std::string pa = m3po::testing::ReadFile(a + "/progress.csv"), pb = m3po::testing::ReadFile(b + "/progress.csv");
  EXPECT_EQ(std::count(pa.begin(), pa.end(), '\n'), 1 + 360 / 60);
  EXPECT_EQ(WithoutWallTime(pa), WithoutWallTime(pb));
  EXPECT_NE(WithoutWallTime(pa), "");
  EXPECT_EQ(m3po::testing::ReadFile(a + "/config.ini"), m3po::testing::ReadFile(b + "/config.ini"));
  if (!s.eps_study.empty()) {
    const std::string sa = m3po::testing::ReadFile(a + "/estimates-study.csv");
    EXPECT_EQ(sa, m3po::testing::ReadFile(b + "/estimates-study.csv"));
    // 6 rows per resolution (at most 2, as here) per epoch once the model is fitted (all three epochs here).
    EXPECT_EQ(std::count(sa.begin(), sa.end(), '\n'), 1 + 3 * 6 * static_cast<long>(EpsStudyResolutions(s).size()));
  }
}

class ResumeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ResumeTest, KilledAndResumedRunGivesTheSameProgress) {
  ExpectResumedRunEqualsUninterrupted(Tiny(GetParam()), GetParam());
}

// The oracle's checkpoint holds episode starts and actions; its per-step
// states are rebuilt by replay on resume (agent/model/oracle_model.h).
TEST(TrainerTest, OracleModelRunResumesIdentically) {
  TrainerSettings s = Tiny("m3po");
  s.model = "oracle";
  s.real_ratio = 0.0;
  ExpectResumedRunEqualsUninterrupted(s, "oracle");
}

// The estimator study's log is kept in the checkpoint like progress.csv; its draws are its own.
TEST(TrainerTest, EstimatorStudyRunResumesIdentically) {
  TrainerSettings s = Tiny("m3po");
  s.eps_study = "0.1,1";
  ExpectResumedRunEqualsUninterrupted(s, "study");
}

// The split models checkpoint the learned half and the oracle's record.
TEST(TrainerTest, SplitOracleModelRunResumesIdentically) {
  TrainerSettings s = Tiny("m3po");
  s.model = "oracle-reward";
  ExpectResumedRunEqualsUninterrupted(s, "oracle_reward");
}

// The bound schedule reads the previous epoch's estimates (the no-signal rule), and both
// pi_D references keep their state (the collection record, or the cloned pi_D) in the checkpoint.
TEST(TrainerTest, BoundScheduleRunsResumeIdenticallyWithEitherPiDReference) {
  TrainerSettings s = Tiny("m3po");
  s.k_schedule = "bound:kmax=3";
  ExpectResumedRunEqualsUninterrupted(s, "bound_collectors");
  s.eps_pi_reference = "bc";
  ExpectResumedRunEqualsUninterrupted(s, "bound_bc");
}

INSTANTIATE_TEST_SUITE_P(Algos, ResumeTest,
                         ::testing::Values("pearl", "pearl-vanilla", "m3po", "m2po", "sac", "mbpo", "l2a"));

// The model fit, the elites' predictions, a batch's sampling and the policy
// update split their work over threads without changing a bit.
TEST(TrainerTest, OneAndTwoThreadsGiveTheSameRun) {
  TrainerSettings s = Tiny("m3po");
  s.epochs = 2;
  s.batch_size = 64;  // halves of 32 rows: 19 D_env and 13 D_model rows, then 32 D_model rows.
  s.real_ratio = 0.3;
  s.ensemble_size = 3;
  s.elites = 2;       // two elites to predict side by side.
  s.threads = 1;
  const std::string a = TempDir("threads_1"), b = TempDir("threads_2");
  Trainer(s, a).Run(nullptr);
  s.threads = 2;
  Trainer(s, b).Run(nullptr);
  const std::string pa = m3po::testing::ReadFile(a + "/progress.csv");
  EXPECT_EQ(std::count(pa.begin(), pa.end(), '\n'), 1 + 240 / 60);
  EXPECT_EQ(WithoutWallTime(pa), WithoutWallTime(m3po::testing::ReadFile(b + "/progress.csv")));
}

// A run started on one thread may resume on two (a sweep given --threads), and
// resume again from the checkpoint that records two while config.ini says one.
TEST(TrainerTest, ResumeOnAnotherThreadCountGivesTheSameRun) {
  TrainerSettings s = Tiny("m3po");
  s.threads = 1;
  const std::string a = TempDir("resume_threads_a"), b = TempDir("resume_threads_b");
  Trainer(s, a).Run(nullptr);
  Trainer(s, b).Run(nullptr, 1);
  EXPECT_THROW(Trainer::Resume(b, -1), std::invalid_argument);
  {
    std::unique_ptr<Trainer> t = Trainer::Resume(b, 2);
    EXPECT_EQ(t->settings().threads, 2);
    t->Run(nullptr, 1);
  }
  std::unique_ptr<Trainer> t = Trainer::Resume(b);
  EXPECT_EQ(t->settings().threads, 2);
  t->Run(nullptr);
  EXPECT_EQ(t->epoch(), 3);
  EXPECT_EQ(WithoutWallTime(m3po::testing::ReadFile(a + "/progress.csv")),
            WithoutWallTime(m3po::testing::ReadFile(b + "/progress.csv")));
  EXPECT_EQ(m3po::testing::ReadFile(a + "/config.ini"), m3po::testing::ReadFile(b + "/config.ini"));
}

TEST(TrainerTest, DifferentSeedsGiveDifferentRuns) {
  TrainerSettings s = Tiny("pearl");
  s.epochs = 1;
  const std::string a = TempDir("seed_a"), b = TempDir("seed_b");
  Trainer(s, a).Run(nullptr);
  s.seed = 12;
  Trainer(s, b).Run(nullptr);
  EXPECT_NE(WithoutWallTime(m3po::testing::ReadFile(a + "/progress.csv")), WithoutWallTime(m3po::testing::ReadFile(b + "/progress.csv")));
}

TEST(TrainerTest, WritesResolvedConfigAndRefusesToOverwriteARun) {
  TrainerSettings s = Tiny("pearl");
  s.epochs = 1;
  const std::string d = TempDir("config");
  Trainer(s, d).Run(nullptr);
  TrainerSettings back;
  LoadSettingsIni(m3po::testing::ReadFile(d + "/config.ini"), "config.ini", &back);
  EXPECT_EQ(SettingsToIni(back), SettingsToIni(s));
  EXPECT_THROW(Trainer(s, d), std::invalid_argument);
  EXPECT_THROW(Trainer::Resume(TempDir("nothing_here")), std::invalid_argument);
}

// One trainer per run folder (dir/run.lock): a second one, fresh or resuming,
// is refused naming the folder and the first one's process while it lives.
TEST(TrainerTest, ASecondTrainerInTheSameFolderIsRefusedWhileTheFirstRuns) {
  TrainerSettings s = Tiny("pearl");
  s.epochs = 2;
  const std::string d = TempDir("locked");
  auto refusal = [&](auto&& start) {
    try {
      start();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string held = "run directory " + d + " is in use by another trainer (" + d +
                           "/run.lock is locked by process " + std::to_string(::getpid()) + ")";
  {
    Trainer first(s, d);
    EXPECT_NE(refusal([&] { Trainer second(s, d); }).find(held), std::string::npos);
    first.Run(nullptr, 1);
    EXPECT_NE(refusal([&] { Trainer::Resume(d); }).find(held), std::string::npos);
  }
  std::unique_ptr<Trainer> resumed = Trainer::Resume(d);  // The first one has let go.
  EXPECT_EQ(resumed->epoch(), 1);
}

// Where run.lock cannot be taken at all (here it is a folder; on a cluster, a
// filesystem without locks) the run goes on and events.log says it is unguarded.
TEST(TrainerTest, ARunWhoseLockCannotBeTakenTrainsAndSaysSo) {
  TrainerSettings s = Tiny("pearl");
  s.epochs = 1;
  const std::string d = TempDir("unlockable");
  std::filesystem::create_directories(d + "/run.lock");
  Trainer t(s, d);
  t.Run(nullptr);
  EXPECT_EQ(t.epoch(), 1);
  const std::string events = m3po::testing::ReadFile(d + "/events.log");
  EXPECT_NE(events.find("not guarded by run.lock (cannot open lock file " + d + "/run.lock"), std::string::npos)
      << events;
}

TEST(TrainerTest, CorruptCheckpointIsAnErrorNamingTheFile) {
  TrainerSettings s = Tiny("pearl");
  s.epochs = 1;
  const std::string d = TempDir("corrupt");
  Trainer(s, d).Run(nullptr);
  const std::string bytes = m3po::testing::ReadFile(d + "/checkpoint.bin");
  std::ofstream(d + "/checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  try {
    Trainer::Resume(d);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
  }
}

// One flipped byte anywhere (settings text, loop counters, stores, networks,
// progress rows) or one appended byte is refused: the whole file carries a
// checksum (agent/checkpoint.h), so nothing resumes with a field silently wrong.
TEST(TrainerTest, AFlippedOrAppendedByteIsRefusedByTheChecksum) {
  TrainerSettings s = Tiny("m3po");
  s.epochs = 1;
  const std::string d = TempDir("checksum");
  Trainer(s, d).Run(nullptr);
  const std::string good = m3po::testing::ReadFile(d + "/checkpoint.bin");
  const auto expect_refused = [&](const std::string& bytes, const std::string& what) {
    std::ofstream(d + "/checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes;
    try {
      Trainer::Resume(d);
      ADD_FAILURE() << what << ": expected an error";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << what << ": " << e.what();
    }
  };
  for (size_t at : {size_t{40}, good.size() / 3, good.size() / 2, good.size() - 20}) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    expect_refused(bad, "byte " + std::to_string(at) + " flipped");
  }
  expect_refused(good + "x", "a byte appended");
  std::ofstream(d + "/checkpoint.bin", std::ios::binary | std::ios::trunc) << good;
  EXPECT_EQ(Trainer::Resume(d)->epoch(), 1);  // The intact file still resumes.
}

// Every file of a directory with its bytes, to show a refusal changed nothing.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    files[e.path().filename().string()] = m3po::testing::ReadFile(e.path().string());
  }
  return files;
}

std::string ResumeError(const std::string& dir) {
  try {
    Trainer::Resume(dir);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(resumed)";
}

TEST(TrainerTest, ResumeRefusesAConfigIniThatDisagreesWithTheCheckpoint) {
  TrainerSettings s = Tiny("sac");
  s.epochs = 2;
  const std::string d = TempDir("config_disagrees");
  Trainer(s, d).Run(nullptr, 1);
  const std::string config = m3po::testing::ReadFile(d + "/config.ini");
  std::string edited = config;
  edited.replace(edited.find("seed = 11"), 9, "seed = 12");
  std::ofstream(d + "/config.ini", std::ios::trunc) << edited;
  const auto before = Snapshot(d);
  const std::string e = ResumeError(d);
  EXPECT_NE(e.find("config.ini sets seed = 12 but the checkpoint's run has seed = 11"), std::string::npos) << e;
  EXPECT_EQ(before, Snapshot(d));
  std::filesystem::remove(d + "/config.ini");
  EXPECT_NE(ResumeError(d).find("no config.ini there"), std::string::npos);
  std::ofstream(d + "/config.ini", std::ios::trunc) << config;
  EXPECT_EQ(Trainer::Resume(d)->epoch(), 1);
}

// A checkpoint whose epoch counter is rewritten (and its checksum recomputed,
// as a buggy writer would leave it) is refused naming the counter.
TEST(TrainerTest, ResumeRefusesCountersTheSettingsCannotProduce) {
  TrainerSettings s = Tiny("sac");
  s.epochs = 2;
  const std::string d = TempDir("counters");
  Trainer(s, d).Run(nullptr, 1);
  const std::string path = d + "/checkpoint.bin";
  const std::string body = common::VerifiedBody(m3po::testing::ReadFile(path), path);
  // The "loop" section's tag (a u64 length, then the bytes), then the epoch as an int32.
  const size_t at = body.find(std::string("\x04\0\0\0\0\0\0\0loop", 12)) + 12;
  ASSERT_NE(at, std::string::npos + 12);
  const auto with_epoch = [&](std::int32_t epoch) {
    std::string b = body;
    std::memcpy(&b[at], &epoch, sizeof epoch);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << common::WithChecksum(b);
    return Snapshot(d);
  };
  for (const auto& [epoch, why] : std::vector<std::pair<std::int32_t, std::string>>{
           {1 << 30, "epoch 1073741824 is outside [1, 2]"},
           {0, "epoch 0 is outside [1, 2]"},
           {2, "D_env holds 120 steps, 2 epochs of 120 make 240"}}) {
    const auto before = with_epoch(epoch);
    const std::string e = ResumeError(d);
    EXPECT_NE(e.find(path + ": inconsistent counters: " + why), std::string::npos) << e;
    EXPECT_EQ(before, Snapshot(d)) << "epoch " << epoch;
  }
  with_epoch(1);
  EXPECT_EQ(Trainer::Resume(d)->epoch(), 1);
}

TEST(TrainerTest, OutOntoAFolderOfOtherFilesIsRefused) {
  TrainerSettings s = Tiny("sac");
  s.epochs = 1;
  const std::string d = TempDir("foreign_files");
  std::filesystem::create_directories(d);
  std::ofstream(d + "/thesis.tex") << "x";
  try {
    Trainer(s, d);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("holds 'thesis.tex', which no run writes"), std::string::npos) << e.what();
  }
  EXPECT_EQ((std::map<std::string, std::string>{{"thesis.tex", "x"}}), Snapshot(d));
  // An empty folder, or one a run left before its first checkpoint (and a sweep runner's log), is fine.
  std::filesystem::remove(d + "/thesis.tex");
  std::ofstream(d + "/train.log") << "==== m3po sweep\n";
  std::ofstream(d + "/progress.csv") << "samples\n";
  EXPECT_NO_THROW(Trainer(s, d));
}

// The non-finite-update guard (agent/update_guard.h), exercised by writing NaN into the rewards of chosen
// policy batches (TrainerHooks): the update is skipped and logged, training
// goes on; max_nan_failures in a row end the run with a message naming
// events.log, and the checkpoint of the last finished epoch stays loadable.
TEST(TrainerTest, NonFiniteUpdatesAreSkippedLoggedAndRepeatedOnesStopTheRun) {
  TrainerSettings s = Tiny("pearl");
  s.max_nan_failures = 3;
  const std::string d = TempDir("nan_skip");
  {
    Trainer t(s, d);
    int poisoned = 0;
    t.set_hooks({[&](long samples, int, TransitionBatch& b) {
      if (samples == 100 || samples == 101) {  // two failures in a row, then good updates again
        b.reward(0) = std::numeric_limits<float>::quiet_NaN();
        ++poisoned;
      }
    }});
    t.Run(nullptr);
    EXPECT_EQ(poisoned, 2);
    EXPECT_EQ(t.epoch(), 3);
  }
  const std::string events = m3po::testing::ReadFile(d + "/events.log");
  EXPECT_EQ(std::count(events.begin(), events.end(), '\n'), 2) << events;
  EXPECT_NE(events.find("non-finite"), std::string::npos) << events;
  // The last row's nan_events column counts both.
  std::istringstream csv(m3po::testing::ReadFile(d + "/progress.csv"));
  std::string header, line, last;
  std::getline(csv, header);
  while (std::getline(csv, line)) last = line;
  const auto column = [](const std::string& row, int i) {
    std::stringstream ls(row);
    std::string c;
    for (int k = 0; k <= i; ++k) std::getline(ls, c, ',');
    return c;
  };
  int nan_col = 0;
  while (nan_col < 100 && column(header, nan_col) != "nan_events") ++nan_col;
  EXPECT_EQ(column(last, nan_col), "2");

  const std::string stop = TempDir("nan_stop");
  {
    Trainer t(s, stop);
    t.set_hooks({[](long samples, int, TransitionBatch& b) {
      if (samples > 150) b.reward.setConstant(std::numeric_limits<float>::infinity());  // from epoch 1 on
    }});
    try {
      t.Run(nullptr);
      FAIL() << "expected the run to stop";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("3 non-finite updates in a row"), std::string::npos) << what;
      EXPECT_NE(what.find("events.log"), std::string::npos) << what;
    }
  }  // The stopped trainer's process ends (and lets go of the folder) ...
  std::unique_ptr<Trainer> resumed = Trainer::Resume(stop);  // epoch 0's checkpoint survives
  EXPECT_EQ(resumed->epoch(), 1);
}

}  // namespace
}  // namespace m3po::agent
