// The estimator study's re-measurement (agent/estimate_study.h) against closed forms.
#include "agent/estimate_study.h"

#include <gtest/gtest.h>

#include <cmath>

#include "estimators/action_cells.h"
#include "estimators/gaussian.h"

namespace m3po::agent {
namespace {

// One member predicting y + d with (almost) no spread, on `rows` rows of one output.
ElitePredictions Shifted(double d, int rows) {
  ElitePredictions p;
  p.target = Eigen::MatrixXd::Constant(rows, 1, 0.5);
  p.means.push_back(Eigen::MatrixXd::Constant(rows, 1, 0.5 + d));
  p.log_stds.push_back(Eigen::MatrixXd::Constant(rows, 1, -30.0));
  return p;
}

// TV(N(y, s^2), N(y + d, s^2)) = erf(|d| / (2 sqrt(2) s)), by hand.
double SmoothedTv(double d, double s) { return std::erf(std::abs(d) / (2.0 * std::sqrt(2.0) * s)); }

StudyInputs ModelRows(const Eigen::VectorXd& output_std, ElitePredictions fresh, ElitePredictions holdout) {
  StudyInputs in;
  in.output_std = output_std;
  in.fresh = std::move(fresh);
  in.holdout = std::move(holdout);
  return in;
}

TEST(EstimateStudyTest, MatchesTheClosedFormAtEveryResolutionInBothUnits) {
  const ElitePredictions fresh = Shifted(0.2, 50), holdout = Shifted(0.05, 40);
  const Eigen::VectorXd output_std = Eigen::VectorXd::Constant(1, 2.0);
  std::mt19937_64 rng(3);
  const std::vector<StudyRow> rows = MeasureStudy({0.1, 1.0}, ModelRows(output_std, fresh, holdout), rng);
  ASSERT_EQ(rows.size(), 12u);  // 2 resolutions x (2 units x 2 aggregations, eps_pi pre-tanh and in cells).
  for (size_t i = 0; i < rows.size(); ++i) {
    const StudyRow& r = rows[i];
    EXPECT_EQ(r.resolution, i < 6 ? 0.1 : 1.0);
    if (i % 6 >= 4) {
      // No policy heads: eps_pi's rows, nan.
      EXPECT_EQ(r.units, i % 6 == 4 ? StudyRow::Units::kPreTanh : StudyRow::Units::kActionCell);
      EXPECT_TRUE(std::isnan(r.eps_m) && std::isnan(r.policy_shift.eps_pi));
      continue;
    }
    const bool per_std = r.units == StudyRow::Units::kPerStd;
    EXPECT_EQ(per_std, (i % 6) / 2 == 1);
    EXPECT_EQ(r.per_dim, i % 6 % 2 == 1);
    EXPECT_TRUE(std::isnan(r.policy_shift.eps_pi));
    // Per std: s times the output's standard deviation 2.
    const double s = r.resolution * (per_std ? 2.0 : 1.0);
    // One dimension: the closed-form bound is exact; the joint Monte Carlo TV within its noise.
    const double tol = r.per_dim ? 1e-9 : 4 * r.eps_m_prime_std_error + 1e-9;
    EXPECT_NEAR(r.eps_m_prime, SmoothedTv(0.2, s), tol) << i;
    EXPECT_NEAR(r.eps_m, SmoothedTv(0.05, s), r.per_dim ? 1e-9 : 4 * r.eps_m_std_error + 1e-9) << i;
    EXPECT_TRUE(r.eps_m_prime_by_depth.empty());
  }
  // By hand: erf(0.2 / (2 sqrt(2) 0.1)) = erf(0.70711) = 0.68269 (the one-sigma mass).
  EXPECT_NEAR(rows[1].eps_m_prime, 0.682689, 1e-6);
}

// Adding the same noise to both laws never raises their TV (data processing), and each term of
// the closed-form bound (Hellinger, product coupling, Pinsker, Bretagnolle-Huber) obeys it:
// the per-dim rows fall as s grows, on multi-output predictions of two members.
TEST(EstimateStudyTest, PerDimensionErrorsNeverRiseWithTheResolution) {
  std::mt19937_64 gen(11);
  std::normal_distribution<double> n(0, 1);
  ElitePredictions p;
  p.target = Eigen::MatrixXd::NullaryExpr(64, 4, [&] { return n(gen); });
  for (int m = 0; m < 2; ++m) {
    p.means.push_back(p.target + 0.3 * Eigen::MatrixXd::NullaryExpr(64, 4, [&] { return n(gen); }));
    p.log_stds.push_back(Eigen::MatrixXd::NullaryExpr(64, 4, [&] { return -1.0 + 0.5 * n(gen); }));
  }
  const Eigen::VectorXd output_std = (Eigen::VectorXd(4) << 0.5, 1, 2, 4).finished();
  const std::vector<double> resolutions = {0.01, 0.03, 0.1, 0.3, 1, 3, 10};
  std::mt19937_64 rng(4);
  const std::vector<StudyRow> rows = MeasureStudy(resolutions, ModelRows(output_std, p, p), rng);
  ASSERT_EQ(rows.size(), 6 * 5 + 5 * 2u);  // eps_pi in cells only up to width 2.
  for (StudyRow::Units units : {StudyRow::Units::kTarget, StudyRow::Units::kPerStd}) {
    std::vector<const StudyRow*> per_dim;
    for (const StudyRow& r : rows) {
      if (r.units == units && r.per_dim) per_dim.push_back(&r);
    }
    ASSERT_EQ(per_dim.size(), resolutions.size());
    for (size_t i = 1; i < per_dim.size(); ++i) {
      EXPECT_EQ(per_dim[i]->resolution, resolutions[i]);
      EXPECT_LE(per_dim[i]->eps_m_prime, per_dim[i - 1]->eps_m_prime + 1e-12) << "s = " << resolutions[i];
    }
    EXPECT_GT(per_dim.front()->eps_m_prime, 0.95);  // s = 0.01: distinguishable.
    EXPECT_LT(per_dim.back()->eps_m_prime, 0.2);    // s = 10: hardly.
  }
}

TEST(EstimateStudyTest, WithoutDataTheRowsAreNanAndTheLogLineIsAsDocumented) {
  std::mt19937_64 rng(1);
  const std::vector<StudyRow> rows = MeasureStudy({0.3}, ModelRows(Eigen::VectorXd::Ones(1), {}, {}), rng);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_TRUE(std::isnan(rows[0].eps_m));
  EXPECT_TRUE(std::isnan(rows[3].eps_m_prime));
  EXPECT_EQ(StudyLog::Format(2000, 1, rows[3]), "2000,1,0.3,std,per-dim,nan,nan,nan,nan,,nan,nan,nan,nan");
  EXPECT_EQ(StudyLog::Format(2000, 1, rows[4]), "2000,1,0.3,pre-tanh,joint,nan,nan,nan,nan,,nan,nan,nan,nan");
  EXPECT_EQ(StudyLog::Format(2000, 1, rows[5]), "2000,1,0.3,action-cell,joint,nan,nan,nan,nan,,nan,nan,nan,nan");
  StudyRow r;
  r.resolution = 0.1;
  r.eps_m = 0.25;
  r.eps_m_std_error = 0.01;
  r.eps_m_prime = 0.5;
  r.eps_m_prime_std_error = 0.02;
  r.eps_m_prime_by_depth = {0.5, 0.75};
  r.policy_shift.eps_pi = 0.875;
  r.policy_shift.eps_pi_std_error = 0.125;
  r.policy_shift.tv_mean = 0.5;
  r.policy_shift.tv_mean_std_error = 0.0625;
  EXPECT_EQ(StudyLog::Format(3000, 2, r), "3000,2,0.1,target,joint,0.25,0.01,0.5,0.02,0.5;0.75,0.875,0.125,0.5,0.0625");
  EXPECT_EQ(StudyLog::Header(),
            "samples,epoch,resolution,units,aggregation,eps_m,eps_m_std_error,eps_m_prime,eps_m_prime_std_error,"
            "eps_m_prime_by_depth,eps_pi,eps_pi_std_error,eps_pi_tv_mean,eps_pi_tv_mean_std_error");
}

// The same pair of one-dimensional heads on every row: pi_phi N(0.4, e^-4), the
// collector N(-0.1, e^-2) (pre-tanh), 1000 draws per row.
StudyInputs OneDimensionalHeads(int rows) {
  StudyInputs in;
  in.heads.mean_pi = Eigen::MatrixXd::Constant(rows, 1, 0.4);
  in.heads.log_std_pi = Eigen::MatrixXd::Constant(rows, 1, -2.0);
  in.heads.mean_d = Eigen::MatrixXd::Constant(rows, 1, -0.1);
  in.heads.log_std_d = Eigen::MatrixXd::Constant(rows, 1, -1.0);
  in.heads.uniform = Eigen::VectorXi::Zero(rows);
  in.policy_shift.mc_samples = 1000;
  return in;
}

// eps_pi's rows: both heads jittered by N(0, s^2) before tanh, so on one-dimensional Gaussian
// heads TV(N(m1, v1 + s^2), N(m2, v2 + s^2)) in closed form, falling with s; none above 10.
TEST(EstimateStudyTest, PolicyShiftRowsAreTheJitteredTvOfTheHeads) {
  const StudyInputs in = OneDimensionalHeads(300);
  std::mt19937_64 rng(8);
  const std::vector<double> resolutions = {0.03, 0.3, 3, 30};
  const std::vector<StudyRow> out = MeasureStudy(resolutions, in, rng);
  ASSERT_EQ(out.size(), 6u + 6 + 5 + 4);  // Cells up to width 2, pre-tanh jitter up to 10.
  double last = 1;
  const size_t pre_tanh_rows[] = {4, 10, 16};
  for (size_t i = 0; i < 3; ++i) {
    const StudyRow& r = out[pre_tanh_rows[i]];
    ASSERT_EQ(r.units, StudyRow::Units::kPreTanh);
    const double s = resolutions[i];
    const double want = estimators::TvGaussian1d(0.4, std::sqrt(std::exp(-4.0) + s * s), -0.1,
                                                 std::sqrt(std::exp(-2.0) + s * s));
    EXPECT_NEAR(r.policy_shift.tv_mean, want, 4 * r.policy_shift.tv_mean_std_error + 1e-9) << s;
    EXPECT_NEAR(r.policy_shift.eps_pi, want, 0.02) << s;  // Every history alike: the quantile is the value.
    EXPECT_GE(r.policy_shift.eps_pi_std_error, 1.0 / 1000);
    EXPECT_TRUE(std::isnan(r.eps_m));
    EXPECT_LT(want, last);
    last = want;
  }
  for (const StudyRow& r : out) EXPECT_FALSE(r.resolution == 30 && r.units == StudyRow::Units::kPreTanh);
}

// eps_pi's rows in action cells: on one-dimensional heads the cell TV is exact per
// dimension (its bounds meet), so the Monte Carlo mean agrees with it; nested
// cells (2, 1, 0.5, 0.25) never lower it as they refine, one cell of width 2 sees
// no shift, and none is above the unsmoothed TV.
TEST(EstimateStudyTest, PolicyShiftRowsInCellsAreTheExactCellTv) {
  const StudyInputs in = OneDimensionalHeads(200);
  const double unsmoothed = estimators::TvGaussian1d(0.4, std::exp(-2.0), -0.1, std::exp(-1.0));
  std::mt19937_64 rng(9);
  double coarser = 0;
  for (double w : {2.0, 1.0, 0.5, 0.25}) {
    const std::vector<StudyRow> out = MeasureStudy({w}, in, rng);
    ASSERT_EQ(out.back().units, StudyRow::Units::kActionCell);
    const PolicyShiftValues& p = out.back().policy_shift;
    Eigen::VectorXd kl(1), tv(1), se(1), lower(1), upper(1);
    std::mt19937_64 r(1);
    estimators::CellShiftRows(in.heads.mean_pi.topRows(1), in.heads.log_std_pi.topRows(1), in.heads.mean_d.topRows(1),
                              in.heads.log_std_d.topRows(1), in.heads.uniform.head(1), estimators::ActionCells(w), 2,
                              r, kl, tv, se, lower, upper);
    EXPECT_NEAR(p.tv_mean, lower(0), 4 * p.tv_mean_std_error + 1e-9) << w;
    EXPECT_GE(lower(0), coarser - 1e-12) << w;
    EXPECT_LE(lower(0), unsmoothed) << w;
    if (w == 2.0) {
      EXPECT_LT(p.tv_mean, 1e-12);
    }
    coarser = lower(0);
  }
  EXPECT_GT(coarser, 0.5);
}

}  // namespace
}  // namespace m3po::agent
