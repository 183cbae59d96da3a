// The live estimators in the trainer and the bound-guided k (section 5, Theorems 3 and 5).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "agent/trainer.h"
#include "estimators/gaussian.h"

#include "tiny_trainer_settings.h"

namespace m3po::agent {
namespace {

// progress.csv as columns by header name.
std::map<std::string, std::vector<std::string>> Columns(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names;
  std::map<std::string, std::vector<std::string>> cols;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (names.empty()) {
      names = cells;
      continue;
    }
    for (size_t i = 0; i < cells.size() && i < names.size(); ++i) cols[names[i]].push_back(cells[i]);
  }
  return cols;
}

std::string TempDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/trainer_estimates_test_" + name;
  std::filesystem::remove_all(d);
  return d;
}

// Two point-mass epochs of 300 steps with tiny networks: the model is fitted
// at 100 and 200 samples, so each epoch ends with 100 untrained-on rows.
TrainerSettings Short(const std::string& algo) {
  TrainerSettings s = testing::TinyPointMass(algo);
  s.seed = 5;
  s.epochs = 2;
  s.steps_per_epoch = 300;
  s.random_steps = 100;
  s.eval_every = 300;
  s.eval_episodes = 1;
  s.rollout_every = 50;
  s.model_train_every = 100;
  return s;
}

TEST(KScheduleDecideTest, BoundPicksOneWhenTheModelIsWorseThanThePolicyShift) {
  const KSchedule s = KSchedule::Parse("bound:kmax=10");
  Estimates e;
  EXPECT_EQ(s.Decide(0, e, 0.99, 1).k, 1);  // No estimates yet: k = 1.
  e.eps_pi = 0.1;
  e.eps_m_prime = 0.3;
  EXPECT_EQ(s.Decide(1, e, 0.99, 4).k, 1);
  e.eps_pi = 0.3;
  e.eps_m_prime = 0.01;
  EXPECT_GT(s.Decide(1, e, 0.99, 1).k, 1);
  e.eps_m_prime = std::nan("");  // A missing estimate keeps the previous k.
  EXPECT_EQ(s.Decide(2, e, 0.99, 6).k, 6);
}

TEST(KScheduleDecideTest, Theorem7NeedsRewardErrorAndRMax) {
  const KSchedule s = KSchedule::Parse("bound:theorem=7,kmax=10");
  Estimates e;
  e.eps_pi = 0.3;
  e.eps_m_prime = 0.01;
  EXPECT_EQ(s.Decide(1, e, 0.9, 1).k, 1);  // eps_r, r_max missing.
  e.eps_r = 0.0;
  e.r_max = 1.0;
  EXPECT_NO_THROW(s.Decide(1, e, 0.9, 1));  // All four present: ChooseK runs.
  EXPECT_EQ(KSchedule::Parse("fixed:3").Decide(0, e, 0.9, 1).k, 3);
}

// Two epochs of a short M3PO run with a bound schedule: the estimates after
// epoch 0, the k that KSchedule::Decide makes of them for epoch 1, and progress.csv.
struct BoundRun {
  Estimates estimates;
  int want_k = 0;
  std::string want_reason;
  std::map<std::string, std::vector<std::string>> cols;
};

BoundRun RunWithBound(const std::string& schedule, const std::string& name) {
  TrainerSettings s = Short("m3po");
  s.k_schedule = schedule;
  const std::string d = TempDir(name);
  Trainer t(s, d);
  t.Run(nullptr, 1);
  BoundRun r;
  r.estimates = t.estimates();
  const KDecision want = KSchedule::Parse(schedule).Decide(1, r.estimates, s.gamma, 1);
  r.want_k = want.k;
  r.want_reason = want.reason;
  t.Run(nullptr);
  r.cols = Columns(d + "/progress.csv");
  return r;
}

TEST(TrainerEstimatesTest, ShortM3poRunLogsEstimatesAndTheBoundK) {
  BoundRun run = RunWithBound("bound:kmax=5", "m3po");
  const Estimates& e = run.estimates;
  auto& cols = run.cols;
  for (double v : {e.eps_m, e.eps_pi, e.eps_m_prime}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_TRUE(std::isfinite(e.eps_pi_kl));
  EXPECT_GT(e.r_max, 0.0);
  ASSERT_EQ(cols["k"].size(), 2u);
  EXPECT_EQ(cols["k"][0], "1");  // Before the first estimates.
  EXPECT_EQ(cols["k"][1], std::to_string(run.want_k));
  ASSERT_EQ(cols["k_reason"].size(), 2u);
  EXPECT_EQ(cols["k_reason"][0], "not-ready");
  EXPECT_EQ(cols["k_reason"][1], run.want_reason);
  EXPECT_EQ(cols["bound"][0], "nan");
  EXPECT_EQ(cols["vacuous"][0], "nan");
  EXPECT_TRUE(cols["vacuous"][1] == "0" || cols["vacuous"][1] == "1") << cols["vacuous"][1];
  EXPECT_TRUE(std::isfinite(std::stod(cols["bound"][1])));
  EXPECT_TRUE(std::isfinite(e.eps_pi_std_error));
  EXPECT_GE(e.eps_pi_std_error, 1.0 / 128);  // floored at the Monte Carlo resolution
  for (const char* name : {"eps_m", "eps_pi", "eps_m_prime"}) {
    for (const std::string& cell : cols[name]) {
      const double v = std::stod(cell);
      EXPECT_TRUE(std::isfinite(v)) << name;
      EXPECT_GE(v, 0.0) << name;
      EXPECT_LE(v, 1.0) << name;
    }
  }
  EXPECT_EQ(cols["slope"][1], "nan");  // Two points: not identifiable yet.
}

TEST(TrainerEstimatesTest, DepthAwareRunLogsThePerDepthErrorsAndChoosesKFromThem) {
  BoundRun run = RunWithBound("bound:theorem=depth,kmax=4", "depth");
  const Estimates& e = run.estimates;
  auto& cols = run.cols;
  ASSERT_EQ(e.eps_m_prime_by_depth.size(), 10u);  // EstimateSettings' depths (>= the schedule's kmax).
  for (double v : e.eps_m_prime_by_depth) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  ASSERT_EQ(cols["k"].size(), 2u);
  EXPECT_EQ(cols["k"][1], std::to_string(run.want_k));
  // The column holds the ten values, `;`-separated, of the row's epoch.
  std::stringstream cell(cols["eps_m_prime_by_depth"][0]);
  std::string v;
  int n = 0;
  for (; std::getline(cell, v, ';'); ++n) EXPECT_NEAR(std::stod(v), e.eps_m_prime_by_depth[n], 1e-8);  // %.9g
  EXPECT_EQ(n, 10);
}

// The smoothed TV tends to 0 as the resolution grows and to 1 as it shrinks
// (estimators/model_error.h); eps_m, eps_m' and every E_j must follow the setting.
TEST(TrainerEstimatesTest, EpsResolutionSetsTheSmoothingOfEveryModelError) {
  const auto measure = [](double resolution, int per_std, const std::string& name) {
    TrainerSettings s = Short("m3po");
    s.eps_resolution = resolution;
    s.eps_resolution_per_std = per_std;
    Trainer t(s, TempDir(name));
    t.Run(nullptr, 1);
    return t.estimates();
  };
  for (int per_std : {0, 1}) {
    const Estimates coarse = measure(1e4, per_std, "coarse"), fine = measure(1e-5, per_std, "fine");
    const Estimates mid = measure(0.1, per_std, "mid");
    EXPECT_LT(coarse.eps_m, 1e-3) << per_std;
    EXPECT_LT(coarse.eps_m_prime, 1e-3) << per_std;
    EXPECT_GT(fine.eps_m, 0.999) << per_std;
    EXPECT_GT(fine.eps_m_prime, 0.999) << per_std;
    ASSERT_FALSE(coarse.eps_m_prime_by_depth.empty());
    for (size_t j = 0; j < coarse.eps_m_prime_by_depth.size(); ++j) {
      EXPECT_LT(coarse.eps_m_prime_by_depth[j], 1e-3) << j;
      EXPECT_GT(fine.eps_m_prime_by_depth[j], 0.999) << j;
    }
    EXPECT_GT(mid.eps_m_prime, coarse.eps_m_prime);
    EXPECT_LT(mid.eps_m_prime, fine.eps_m_prime);
  }
  // Per-std differs from absolute at the same s (the point-mass outputs' stds are not 1); the
  // default, auto, is point-mass's own 0.1 in target units (EnvSpec::model_error_resolution).
  const double abs = measure(0.1, 0, "abs").eps_m_prime;
  EXPECT_NE(measure(0.1, 1, "std").eps_m_prime, abs);
  EXPECT_EQ(measure(kAutoSetting, 0, "auto").eps_m_prime, abs);
}

TEST(EpsMHoldoutTest, IsAFixedShareOfTheStepsIndependentOfOrder) {
  for (double share : {0.0, 0.1, 0.3}) {
    long held = 0;
    for (long i = 0; i < 100000; ++i) held += IsEpsMHoldout(i, share);
    EXPECT_NEAR(held / 1e5, share, 0.005) << share;
  }
  // Deterministic, and neighbours are not correlated (no stride pattern).
  long both = 0, first = 0;
  for (long i = 0; i < 100000; ++i) {
    EXPECT_EQ(IsEpsMHoldout(i, 0.1), IsEpsMHoldout(i, 0.1));
    first += IsEpsMHoldout(i, 0.1);
    both += IsEpsMHoldout(i, 0.1) && IsEpsMHoldout(i + 1, 0.1);
  }
  EXPECT_NEAR(static_cast<double>(both) / first, 0.1, 0.01);
}

// D_env's steps are tagged with the policy that collected them: uniform for the
// random steps, then pi_phi's pre-tanh Gaussian as it acted; eps_pi is measured
// against them, or against a behaviour-cloned pi_D with eps_pi_reference = bc.
TEST(TrainerEstimatesTest, EveryStepIsTaggedWithThePolicyThatCollectedIt) {
  const auto run = [](const std::string& reference) {
    TrainerSettings s = Short("m3po");
    s.epochs = 1;
    s.eps_pi_reference = reference;
    auto t = std::make_unique<Trainer>(s, TempDir("collectors_" + reference));
    t->Run(nullptr);
    return t;
  };
  const std::unique_ptr<Trainer> t = run("collectors");
  const CollectionRecord& c = t->estimator()->collection();
  ASSERT_EQ(c.NumSteps(), t->samples());
  const MetaPolicySettings policy;
  for (long i = 0; i < c.NumSteps(); ++i) {
    ASSERT_EQ(c.IsUniform(i), i < t->settings().random_steps) << "step " << i;
    if (c.IsUniform(i)) continue;
    ASSERT_TRUE(c.Mean(i).allFinite());
    // The head bounds log-std softly in [min_log_std, max_log_std].
    ASSERT_GE(c.LogStd(i).minCoeff(), policy.min_log_std - 1e-4);
    ASSERT_LE(c.LogStd(i).maxCoeff(), policy.max_log_std + 1e-4);
  }
  // The last step acted one policy update ago (updates follow the step), so its recorded
  // Gaussian is pi_phi's at that step's history up to that update: the record is aligned with
  // the windows eps_pi reads.
  const long last = c.NumSteps() - 1;
  TransitionBatch b;
  b.Resize(t->d_env().layout(), 1);
  t->d_env().FillTransition(t->d_env().StepAt(last), b, 0);
  Eigen::MatrixXf mean, log_std;
  t->sac().GaussianParams(b.window, b.obs, &mean, &log_std);
  Eigen::VectorXd lower(1), upper(1);
  estimators::TvBoundsRows(c.Mean(last).transpose().cast<double>(), c.LogStd(last).transpose().cast<double>(),
                           mean.cast<double>(), log_std.cast<double>(), lower, upper);
  EXPECT_LT(upper(0), 0.05);
  const Estimates& e = t->estimates();
  EXPECT_TRUE(std::isfinite(e.eps_pi));
  EXPECT_TRUE(std::isfinite(e.eps_pi_tv_mean_std_error));
  const std::unique_ptr<Trainer> bc = run("bc");
  EXPECT_TRUE(std::isfinite(bc->estimates().eps_pi));
  EXPECT_NE(bc->estimates().eps_pi_tv_mean, e.eps_pi_tv_mean);
  // Measuring never changes training: the same returns either way.
  EXPECT_EQ(bc->d_env().NumSteps(), t->d_env().NumSteps());
  EXPECT_EQ(bc->sac().EncodeState(), t->sac().EncodeState());
}

// eps_aggregation = per-dim reports the closed-form upper bound from per-dimension TVs in place of
// the joint Monte Carlo TV, on the same rows and draws: never below it beyond the Monte Carlo noise.
TEST(TrainerEstimatesTest, PerDimensionAggregationBoundsTheJointModelErrors) {
  const auto measure = [](const std::string& aggregation) {
    TrainerSettings s = Short("m3po");
    s.epochs = 1;
    s.eps_aggregation = aggregation;
    Trainer t(s, TempDir("aggregation_" + aggregation));
    t.Run(nullptr);
    return t.estimates();
  };
  const Estimates joint = measure("joint"), per_dim = measure("per-dim");
  ASSERT_TRUE(std::isfinite(joint.eps_m_prime));
  EXPECT_GE(per_dim.eps_m_prime, joint.eps_m_prime - 4 * joint.eps_m_prime_std_error);
  EXPECT_GE(per_dim.eps_m, joint.eps_m - 4 * joint.eps_m_std_error);
  EXPECT_NE(per_dim.eps_m_prime, joint.eps_m_prime);
  EXPECT_EQ(per_dim.eps_pi, joint.eps_pi);  // eps_pi is not a model error
  ASSERT_EQ(per_dim.eps_m_prime_by_depth.size(), joint.eps_m_prime_by_depth.size());
  for (size_t j = 0; j < joint.eps_m_prime_by_depth.size(); ++j)
    EXPECT_GE(per_dim.eps_m_prime_by_depth[j], joint.eps_m_prime_by_depth[j] - 0.05) << "depth " << j + 1;
}

// The study re-measures on the run's own rows, rollouts and policy heads: at the run's own
// setting its per-dim row (closed form, no Monte Carlo draws) is the progress row's value
// exactly, its eps_pi row (Monte Carlo, its own draws) agrees within the standard errors, and
// turning it on changes neither training nor the run's estimates.
TEST(TrainerEstimatesTest, EstimatorStudyReproducesTheRunsOwnSettingAndChangesNothing) {
  const auto run = [](const std::string& study, const std::string& name) {
    TrainerSettings s = Short("m3po");
    s.eps_aggregation = "per-dim";
    s.eps_resolution = 0.1;
    s.eps_pi_resolution = 0.1;
    s.eps_study = study;
    const std::string d = TempDir(name);
    Trainer(s, d).Run(nullptr);
    return d;
  };
  const std::string with = run("0.03,0.1,1", "study_on"), without = run("", "study_off");
  EXPECT_FALSE(std::filesystem::exists(without + "/estimates-study.csv"));
  auto on = Columns(with + "/progress.csv"), off = Columns(without + "/progress.csv");
  on.erase("wall_time");
  off.erase("wall_time");
  EXPECT_EQ(on, off);
  auto study = Columns(with + "/estimates-study.csv");
  // 2 epochs x 3 resolutions x (2 units x 2 aggregations of the model errors, eps_pi pre-tanh and in cells).
  ASSERT_EQ(study["samples"].size(), 2u * 3 * 6);
  int matched = 0, matched_pi = 0;
  for (size_t i = 0; i < study["samples"].size(); ++i) {
    const size_t row = i / 18;  // The epoch's progress row.
    if (study["units"][i] == "action-cell") {
      EXPECT_EQ(study["eps_m"][i], "nan");
      const double mean = std::stod(study["eps_pi_tv_mean"][i]);
      EXPECT_TRUE(mean >= 0 && mean <= 1) << i;
      continue;
    }
    if (study["units"][i] == "pre-tanh") {
      EXPECT_EQ(study["eps_m"][i], "nan");
      const double mean = std::stod(study["eps_pi_tv_mean"][i]), se = std::stod(study["eps_pi_tv_mean_std_error"][i]);
      EXPECT_TRUE(mean >= 0 && mean <= 1) << i;
      if (study["resolution"][i] == "0.1") {
        const double run_mean = std::stod(on["eps_pi_tv_mean"][row]);
        const double run_se = std::stod(on["eps_pi_tv_mean_std_error"][row]);
        EXPECT_NEAR(mean, run_mean, 4 * std::hypot(se, run_se) + 1e-9) << "epoch row " << row;
        ++matched_pi;
      }
      continue;
    }
    EXPECT_EQ(study["eps_pi"][i], "nan");
    EXPECT_EQ(study["samples"][i], on["samples"][row]);
    EXPECT_EQ(study["epoch"][i], on["epoch"][row]);
    if (study["resolution"][i] == "0.1" && study["units"][i] == "target" && study["aggregation"][i] == "per-dim") {
      EXPECT_EQ(study["eps_m"][i], on["eps_m"][row]);
      EXPECT_EQ(study["eps_m_std_error"][i], on["eps_m_std_error"][row]);
      EXPECT_EQ(study["eps_m_prime"][i], on["eps_m_prime"][row]);
      EXPECT_EQ(study["eps_m_prime_by_depth"][i], on["eps_m_prime_by_depth"][row]);
      EXPECT_NE(study["eps_m_prime"][i], "nan");
      ++matched;
    }
  }
  EXPECT_EQ(matched, 2);
  EXPECT_EQ(matched_pi, 2);
}

// With eps-pi-cell the run's own eps_pi is the TV in action cells: the study's
// action-cell row at that width measures the same (within the standard errors,
// its own draws), and it is not above the near-raw TV of the study's pre-tanh
// row at s = 0.001 beyond their noise (data processing).
TEST(TrainerEstimatesTest, TheRunsEpsPiInActionCellsIsTheStudysAtThatWidth) {
  TrainerSettings s = Short("m3po");
  s.eps_pi_cell = 0.5;
  s.eps_study = "0.001,0.5";
  const std::string d = TempDir("cells");
  Trainer(s, d).Run(nullptr);
  auto run = Columns(d + "/progress.csv"), study = Columns(d + "/estimates-study.csv");
  int matched = 0;
  for (size_t i = 0; i < study["samples"].size(); ++i) {
    if (study["units"][i] != "action-cell" || study["resolution"][i] != "0.5") continue;
    size_t row = 0;
    while (run["samples"][row] != study["samples"][i]) ++row;
    const double mean = std::stod(study["eps_pi_tv_mean"][i]), se = std::stod(study["eps_pi_tv_mean_std_error"][i]);
    const double run_mean = std::stod(run["eps_pi_tv_mean"][row]);
    const double run_se = std::stod(run["eps_pi_tv_mean_std_error"][row]);
    EXPECT_NEAR(mean, run_mean, 4 * std::hypot(se, run_se) + 1e-9) << "samples " << study["samples"][i];
    for (size_t j = 0; j < study["samples"].size(); ++j) {
      if (study["samples"][j] == study["samples"][i] && study["units"][j] == "pre-tanh" &&
          study["resolution"][j] == "0.001") {
        const double raw = std::stod(study["eps_pi_tv_mean"][j]), raw_se = std::stod(study["eps_pi_tv_mean_std_error"][j]);
        EXPECT_LT(run_mean, raw + 4 * std::hypot(run_se, raw_se)) << "samples " << study["samples"][i];
      }
    }
    ++matched;
  }
  EXPECT_EQ(matched, 2);
}

TEST(TrainerEstimatesTest, PearlLeavesTheEstimatesNan) {
  TrainerSettings s = Short("pearl");
  s.epochs = 1;
  const std::string d = TempDir("pearl");
  Trainer(s, d).Run(nullptr);
  auto cols = Columns(d + "/progress.csv");
  for (const char* name : {"eps_m", "eps_pi", "eps_m_prime", "slope", "eps_pi_kl", "r_max"}) {
    ASSERT_EQ(cols[name].size(), 1u) << name;
    EXPECT_EQ(cols[name][0], "nan") << name;
  }
}

}  // namespace
}  // namespace m3po::agent
