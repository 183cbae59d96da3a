#include "apps/sweep/collect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "apps/sweep/local_runner.h"
#include "common/csv.h"
#include "common/number_format.h"
#include "plots/render.h"
#include "sweep_test_util.h"

namespace m3po::sweep {
namespace {

using m3po::testing::TempDir;

struct Ran {
  TempDir dir;
  SweepFile sweep;
  std::vector<sweep::Run> runs;
  explicit Ran(const std::string& text, bool run = true) {
    testing::WriteText(dir / "s.ini", text);
    sweep = LoadSweepFile(dir / "s.ini");
    runs = ExpandGrid(sweep);
    if (!run) return;
    LocalSettings s;
    s.trainer = FAKE_TRAINER;
    s.jobs = 2;
    std::ostringstream log;
    if (!RunLocal(sweep, runs, s, log).ok()) throw std::runtime_error("sweep failed: " + log.str());
  }
};

CollectSettings TableOnly(const std::string& out) {
  CollectSettings s;
  s.out_dir = out;
  s.draw = false;
  return s;
}

TEST(CollectTest, OneTableWithGridColumns) {
  Ran r(testing::SmallSweep("0 1 2", 3));
  const CollectReport rep = Collect(r.sweep, r.runs, TableOnly(r.dir / "collected"));
  EXPECT_EQ(rep.runs_with_rows, 6);
  EXPECT_EQ(rep.rows, 18);
  EXPECT_TRUE(rep.missing.empty());
  const common::CsvTable t = common::ReadCsv(rep.table);
  ASSERT_EQ(t.rows.size(), 18u);
  // The trainer's columns first (with its extra wall_time), then the missing grid ones.
  EXPECT_EQ(t.header.front(), "samples");
  EXPECT_EQ(t.header[t.header.size() - 2], "run");
  EXPECT_EQ(t.header.back(), "k_schedule");
  const int run = t.Column("run"), algo = t.Column("algo"), seed = t.Column("seed");
  t.Column("wall_time");
  EXPECT_EQ(t.rows[0][run], "point-mass__m3po__fixed-1__seed0");
  EXPECT_EQ(t.rows[17][run], "point-mass__pearl__none__seed2");
  EXPECT_EQ(t.rows[17][algo], "pearl");
  EXPECT_EQ(t.rows[17][seed], "2");
}

TEST(CollectTest, KSchedulesWithCommasAndMissingRuns) {
  Ran r("name = q2\nout = runs\n[grid]\nenvs = point-mass\nalgos = m3po\nk_schedules = fixed:5 linear:1,25,20,100\n"
        "seeds = 0\nepochs = 2\n",
        false);
  // Run only the first; the other has no folder yet.
  LocalSettings s;
  s.trainer = FAKE_TRAINER;
  std::ostringstream log;
  ASSERT_TRUE(RunLocal(r.sweep, {r.runs[0]}, s, log).ok()) << log.str();
  const CollectReport rep = Collect(r.sweep, r.runs, TableOnly(r.dir / "c"));
  EXPECT_EQ(rep.runs_with_rows, 1);
  EXPECT_EQ(rep.missing, (std::vector<std::string>{"point-mass__m3po__linear-1-25-20-100__seed0"}));
  EXPECT_EQ(CurveLabel(r.sweep, r.runs[1]), "m3po linear:1/25/20/100");
  const common::CsvTable t = common::ReadCsv(rep.table);
  EXPECT_EQ(t.rows[0][t.Column("k_schedule")], "fixed:5");
  EXPECT_EQ(t.rows[0][t.Column("k")], "5");
}

TEST(CollectTest, NoRowsAnywhereIsAnError) {
  Ran r(testing::SmallSweep("0", 2), false);
  EXPECT_THROW(Collect(r.sweep, r.runs, TableOnly(r.dir / "c")), std::runtime_error);
}

TEST(CollectTest, MalformedProgressNamesFileAndLine) {
  Ran r(testing::SmallSweep("0", 2));
  testing::WriteText(r.runs[1].dir + "/progress.csv",
                     "samples,epoch,return_mean,return_std,eps_m,eps_pi,eps_m_prime,slope,k,seed,algo,env\n"
                     "100,0,x,0,nan,nan,nan,nan,1,0,pearl,point-mass\n");
  try {
    Collect(r.sweep, r.runs, TableOnly(r.dir / "c"));
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(r.runs[1].dir + "/progress.csv:2"), std::string::npos) << e.what();
  }
}

TEST(CollectTest, DrawsCurvesPerMetricAndEnv) {
  if (plots::FindExecutable("gnuplot").empty()) GTEST_SKIP() << "gnuplot not found (scripts/install-deps.sh installs it)";
  Ran r(testing::SmallSweep("0 1", 3) + "[collect]\nmetrics = return eps_m\n");
  CollectSettings s;
  s.out_dir = r.dir / "figs";
  const CollectReport rep = Collect(r.sweep, r.runs, s);
  // summary.csv, return-point-mass.{png,csv,gp}; eps_m is never measured here.
  ASSERT_EQ(rep.written.size(), 4u);
  EXPECT_EQ(rep.written[0], r.dir / "figs/summary.csv");
  EXPECT_EQ(rep.written[1], r.dir / "figs/return-point-mass.png");
  EXPECT_GT(std::filesystem::file_size(rep.written[1]), 1000u);
  ASSERT_EQ(rep.notes.size(), 1u);
  EXPECT_NE(rep.notes[0].find("eps_m-point-mass: not drawn"), std::string::npos) << rep.notes[0];
  // Mean +- std across the two seeds: returns are 10 * epoch + seed in the fake trainer.
  const common::CsvTable d = common::ReadCsv(rep.written[2]);
  ASSERT_EQ(d.rows.size(), 6u);
  EXPECT_EQ(d.rows[0][0], "m3po");
  EXPECT_DOUBLE_EQ(d.Number(0, d.Column("mean")), 0.5);
  EXPECT_NEAR(d.Number(0, d.Column("std")), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(d.rows[0][d.Column("n")], "2");
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

plots::ProgressRow Row(long samples, double ret, double eps_m = kNan, double k = 1) {
  plots::ProgressRow r;
  r.samples = samples;
  r.return_mean = ret;
  r.eps_m = eps_m;
  r.k = k;
  return r;
}

RunRows Rows(const std::string& algo, long seed, std::vector<plots::ProgressRow> rows) {
  Run run;
  run.env = "point-mass";
  run.algo = algo;
  run.k_schedule = algo == "pearl" ? "" : "linear:1,5,0,10";
  run.seed = seed;
  return {run, std::move(rows)};
}

TEST(CollectTest, SummaryOfTwoSeedsByHand) {
  const Summary s = SummariseFinalResults({Rows("m3po", 0, {Row(100, 4, 0.1, 1), Row(200, 10, 0.2, 3)}),
                                           Rows("m3po", 1, {Row(100, 8, 0.3, 1), Row(200, 20, kNan, 5)})},
                                          {"return", "eps_m", "k"}, 2);
  EXPECT_EQ(s.metrics, (std::vector<std::string>{"eps_m", "k"}));
  ASSERT_EQ(s.groups.size(), 1u);
  const SummaryRow& g = s.groups[0];
  EXPECT_EQ(g.k_schedule, "linear:1/5/0/10");
  EXPECT_EQ(g.samples, 200);
  EXPECT_EQ(g.n, 2);
  EXPECT_DOUBLE_EQ(g.final_mean, 15.0);
  EXPECT_NEAR(g.final_std, 7.0710678118654755, 1e-12);
  // Each run's last two evaluations: (4 + 10) / 2 = 7 and (8 + 20) / 2 = 14.
  EXPECT_DOUBLE_EQ(g.last_mean, 10.5);
  EXPECT_NEAR(g.last_std, 7.0 / std::sqrt(2.0), 1e-12);
  // eps_m: seed 1's nan is skipped, not read as 0.
  ASSERT_EQ(g.metric_means.size(), 2u);
  EXPECT_DOUBLE_EQ(g.metric_means[0], 0.2);
  EXPECT_DOUBLE_EQ(g.metric_means[1], 4.0);
  const auto cells = SummaryCells(s, common::FormatNumber);
  EXPECT_EQ(cells[0], (std::vector<std::string>{"env", "algo", "k_schedule", "samples", "n", "final_mean", "final_std",
                                                "last2_mean", "last2_std", "eps_m_mean", "k_mean"}));
  EXPECT_EQ(cells[1][3], "200");
  EXPECT_EQ(cells[1][5], "15");
}

TEST(CollectTest, SummaryComparesGroupsAtTheirCommonBudget) {
  // Seed 1 crashed after two evaluations: the group is compared at 200
  // samples, seed 0's later row is left out. pearl is its own group; its
  // single run has no standard deviation. The m2po runs share no samples.
  const Summary s = SummariseFinalResults(
      {Rows("m3po", 0, {Row(100, 1), Row(200, 2), Row(300, 30)}), Rows("m3po", 1, {Row(100, 3), Row(200, 6)}),
       Rows("pearl", 0, {Row(100, 5)}), Rows("m2po", 0, {Row(100, 1)}), Rows("m2po", 1, {Row(150, 1)})},
      {"return"}, 2);
  ASSERT_EQ(s.groups.size(), 2u);
  EXPECT_EQ(s.groups[0].algo, "m3po");
  EXPECT_EQ(s.groups[0].samples, 200);
  EXPECT_DOUBLE_EQ(s.groups[0].final_mean, 4.0);
  EXPECT_DOUBLE_EQ(s.groups[0].last_mean, 3.0);  // (1 + 2) / 2 and (3 + 6) / 2.
  EXPECT_EQ(s.groups[1].algo, "pearl");
  EXPECT_EQ(s.groups[1].k_schedule, "none");
  EXPECT_EQ(s.groups[1].n, 1);
  EXPECT_DOUBLE_EQ(s.groups[1].final_mean, 5.0);
  EXPECT_DOUBLE_EQ(s.groups[1].last_mean, 5.0);  // Its first evaluation alone.
  EXPECT_TRUE(std::isnan(s.groups[1].final_std));
  EXPECT_TRUE(s.groups[1].metric_means.empty());
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_NE(s.notes[0].find("point-mass m2po linear:1/5/0/10: its 2 runs share no samples value"), std::string::npos)
      << s.notes[0];
}

// The last N evaluations up to the compared row, each samples value once (its
// last row: a resumed log may repeat one), fewer when a run has fewer.
TEST(CollectTest, LastNAveragesEachRunsLastNEvaluationsByHand) {
  const std::vector<RunRows> runs = {
      Rows("m3po", 0, {Row(100, 1), Row(200, 2), Row(300, 99), Row(300, 3), Row(400, 4), Row(500, 50)}),
      Rows("m3po", 1, {Row(100, 10), Row(200, 20), Row(300, 30), Row(400, 40)})};
  // Compared at 400: seed 0's 2, 3 and 4 (the repeated 300's last row, 3, not 99); seed 1's 20, 30, 40.
  const Summary three = SummariseFinalResults(runs, {"return"}, 3);
  ASSERT_EQ(three.groups.size(), 1u);
  EXPECT_EQ(three.groups[0].samples, 400);
  EXPECT_DOUBLE_EQ(three.groups[0].last_mean, (3.0 + 30.0) / 2);
  EXPECT_NEAR(three.groups[0].last_std, 27.0 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(SummaryCells(three, common::FormatNumber)[0][7], "last3_mean");
  // More than there are: every evaluation, 10 / 4 and 100 / 4.
  const Summary ten = SummariseFinalResults(runs, {"return"}, 10);
  EXPECT_DOUBLE_EQ(ten.groups[0].last_mean, (2.5 + 25.0) / 2);
  EXPECT_EQ(SummaryCells(ten, common::FormatNumber)[0][8], "last10_std");
  // One: the final row itself.
  const Summary one = SummariseFinalResults(runs, {"return"}, 1);
  EXPECT_DOUBLE_EQ(one.groups[0].last_mean, one.groups[0].final_mean);
  EXPECT_THROW(SummariseFinalResults(runs, {"return"}, 0), std::invalid_argument);
}

TEST(CollectTest, WritesTheSummaryWithNanForUnmeasuredMetrics) {
  Ran r(testing::SmallSweep("0 1", 3) + "[collect]\nmetrics = return eps_m k\n");
  // m3po seed 1 stopped after its second epoch.
  const std::string cut = r.runs[1].dir + "/progress.csv";
  std::string text = m3po::testing::ReadFile(cut);
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  testing::WriteText(cut, text);
  const CollectReport rep = Collect(r.sweep, r.runs, TableOnly(r.dir / "c"));
  ASSERT_EQ(rep.written, (std::vector<std::string>{r.dir / "c/summary.csv"}));
  const common::CsvTable t = common::ReadCsv(rep.written[0]);
  ASSERT_EQ(t.rows.size(), 2u);
  // The fake trainer's returns are 10 * epoch + seed; m3po at 200 samples: 10 and 11.
  EXPECT_EQ(t.rows[0][t.Column("algo")], "m3po");
  EXPECT_EQ(t.rows[0][t.Column("samples")], "200");
  EXPECT_DOUBLE_EQ(t.Number(0, t.Column("final_mean")), 10.5);
  EXPECT_NEAR(t.Number(0, t.Column("final_std")), std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(t.Number(0, t.Column("last2_mean")), 5.5);  // The default, 2.
  EXPECT_DOUBLE_EQ(t.Number(0, t.Column("k_mean")), 1.0);
  // pearl finished: 20 and 21 at 300; the fake trainer measures no eps_m.
  EXPECT_EQ(t.rows[1][t.Column("k_schedule")], "none");
  EXPECT_EQ(t.rows[1][t.Column("samples")], "300");
  EXPECT_EQ(t.rows[1][t.Column("n")], "2");
  EXPECT_DOUBLE_EQ(t.Number(1, t.Column("final_mean")), 20.5);
  EXPECT_DOUBLE_EQ(t.Number(1, t.Column("last2_mean")), 15.5);
  EXPECT_EQ(t.rows[1][t.Column("eps_m_mean")], "nan");
  EXPECT_EQ(t.rows[0][t.Column("eps_m_mean")], "nan");
}

}  // namespace
}  // namespace m3po::sweep
