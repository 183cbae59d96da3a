#include "estimators/action_cells.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "estimators/gaussian.h"
#include "estimators/policy_shift.h"

namespace m3po::estimators {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// log(Phi(b) - Phi(a)) in long double, whose range holds Q(z) to z ~ 100: an
// independent reference for the tails.
double ReferenceLogInterval(double a, double b) {
  auto q = [](double z) { return 0.5L * std::erfc(static_cast<long double>(z) / std::sqrt(2.0L)); };
  const long double diff = a >= 0 ? q(a) - q(b) : (b <= 0 ? q(-b) - q(-a) : 1.0L - q(-a) - q(b));
  return static_cast<double>(std::log(diff));
}

TEST(ActionCellsTest, LogNormalIntervalMatchesALongDoubleReferenceInBothTails) {
  const double points[][2] = {{-1, 1},   {-0.3, 0.2}, {0.5, 2},    {-3, -1},   {5, 6},   {30, 30.5},
                              {38, 39},  {60, 60.01}, {-90, -85},  {-kInf, 0}, {2, kInf}, {-kInf, -40},
                              {41, kInf}, {-1e-3, 1e-3}};
  for (const auto& p : points) {
    const double got = LogNormalInterval(p[0], p[1]);
    const double want = ReferenceLogInterval(p[0], p[1]);
    EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, std::fabs(want))) << p[0] << ", " << p[1];
  }
  EXPECT_EQ(LogNormalInterval(-kInf, kInf), 0.0);
  EXPECT_THROW(LogNormalInterval(1, 1), std::invalid_argument);
}

TEST(ActionCellsTest, CellsOfASquashedGaussianAreItsPreTanhMassBetweenTheEdges) {
  const ActionCells cells(0.1);
  ASSERT_EQ(cells.count(), 20);
  EXPECT_EQ(ActionCells(0.3).count(), 7);  // ceil(6.67): cells of 2/7 <= 0.3
  EXPECT_EQ(ActionCells(2.0).count(), 1);
  EXPECT_NEAR(cells.pre_tanh_edges()[10], 0.0, 1e-15);
  EXPECT_NEAR(cells.pre_tanh_edges()[19], std::atanh(0.9), 1e-15);
  std::vector<double> lp(20);
  for (double mu : {-0.7, 0.0, 1.3}) {
    for (double log_std : {-1.0, 0.0, 0.5}) {
      cells.SquashedGaussianLogProbs(mu, log_std, lp.data());
      const double sigma = std::exp(log_std);
      double total = 0;
      for (int j = 0; j < 20; ++j) {
        // Independently: the pre-tanh normal's CDF at atanh of the action edges.
        const double lo = j == 0 ? 0.0 : NormalCdf((std::atanh(-1 + 0.1 * j) - mu) / sigma);
        const double hi = j == 19 ? 1.0 : NormalCdf((std::atanh(-1 + 0.1 * (j + 1)) - mu) / sigma);
        EXPECT_NEAR(std::exp(lp[j]), hi - lo, 1e-12) << mu << " " << log_std << " cell " << j;
        total += std::exp(lp[j]);
      }
      EXPECT_NEAR(total, 1.0, 1e-12);
    }
  }
  // Saturated: tanh(4) = 0.9993, all in the top cell; the others keep finite logs.
  cells.SquashedGaussianLogProbs(4.0, std::log(0.05), lp.data());
  EXPECT_NEAR(lp[19], 0.0, 1e-12);
  for (int j = 0; j < 19; ++j) EXPECT_TRUE(std::isfinite(lp[j])) << j;
  EXPECT_LT(lp[0], lp[18]);
  EXPECT_THROW(ActionCells(0.0), std::invalid_argument);
  EXPECT_THROW(ActionCells(2.5), std::invalid_argument);
}

// Two policies that both saturate (pre-tanh means 3 and 4, sd 0.1) are disjoint
// before tanh (TV 2 Phi(5) - 1) but put all their mass in the same top cell.
TEST(ActionCellsTest, SaturatedPoliciesThatActAlikeAreAlikeInCells) {
  const Eigen::MatrixXd mean_pi = Eigen::MatrixXd::Constant(3, 6, 3.0);
  const Eigen::MatrixXd mean_c = Eigen::MatrixXd::Constant(3, 6, 4.0);
  const Eigen::MatrixXd log_std = Eigen::MatrixXd::Constant(3, 6, std::log(0.1));
  EXPECT_GT(TvGaussian1d(3.0, 0.1, 4.0, 0.1), 0.999999);
  Eigen::VectorXd kl(3), tv(3), se(3), lower(3), upper(3);
  std::mt19937_64 rng(1);
  CellShiftRows(mean_pi, log_std, mean_c, log_std, Eigen::VectorXi::Zero(3), ActionCells(0.1), 64, rng, kl, tv, se,
                lower, upper);
  EXPECT_LT(tv.maxCoeff(), 1e-12);
  EXPECT_LT(upper.maxCoeff(), 1e-12);
  EXPECT_LT(kl.maxCoeff(), 1e-12);
}

// In 2-D with 5 cells per dimension the joint cell laws have 25 cells: the exact
// TV and KL by enumeration, against the estimate and the bounds.
TEST(ActionCellsTest, MatchesEnumerationOfTheJointCells) {
  const ActionCells cells(0.4);
  ASSERT_EQ(cells.count(), 5);
  Eigen::MatrixXd mean_pi(3, 2), log_std_pi(3, 2), mean_c(3, 2), log_std_c(3, 2);
  mean_pi << 0.2, -0.5, 1.0, 0.0, -2.0, 0.3;
  log_std_pi << -0.5, 0.0, -1.0, 0.2, -0.3, -0.3;
  mean_c << -0.3, 0.1, 0.4, 0.9, -1.0, 0.3;
  log_std_c << 0.0, -0.4, -0.2, -0.6, 0.1, 0.4;
  Eigen::VectorXi uniform(3);
  uniform << 0, 0, 1;  // Row 2's collector is the uniform policy.
  Eigen::VectorXd kl(3), tv(3), se(3), lower(3), upper(3);
  std::mt19937_64 rng(7);
  CellShiftRows(mean_pi, log_std_pi, mean_c, log_std_c, uniform, cells, 20000, rng, kl, tv, se, lower, upper);
  for (int i = 0; i < 3; ++i) {
    std::vector<double> c[2], p[2];
    for (int d = 0; d < 2; ++d) {
      std::vector<double> lc(5), lp(5);
      if (uniform(i)) {
        cells.UniformLogProbs(lc.data());
      } else {
        cells.SquashedGaussianLogProbs(mean_c(i, d), log_std_c(i, d), lc.data());
      }
      cells.SquashedGaussianLogProbs(mean_pi(i, d), log_std_pi(i, d), lp.data());
      for (int j = 0; j < 5; ++j) c[d].push_back(std::exp(lc[j])), p[d].push_back(std::exp(lp[j]));
    }
    double exact_tv = 0, exact_kl = 0;
    for (int a = 0; a < 5; ++a) {
      for (int b = 0; b < 5; ++b) {
        const double pc = c[0][a] * c[1][b], pp = p[0][a] * p[1][b];
        exact_tv += 0.5 * std::fabs(pc - pp);
        exact_kl += pc * std::log(pc / pp);
      }
    }
    EXPECT_NEAR(kl(i), exact_kl, 1e-10) << i;
    EXPECT_NEAR(tv(i), exact_tv, 4 * se(i) + 1e-9) << i;
    EXPECT_LT(se(i), 0.005);
    EXPECT_LE(lower(i), exact_tv + 1e-12) << i;
    EXPECT_GE(upper(i), exact_tv - 1e-12) << i;
  }
}

// Reading cells is a post-processing: in 1-D the cell TV never exceeds the
// exact TV of the actions, refining nested cells never lowers it, and the
// bounds meet at the exact per-dimension value.
TEST(ActionCellsTest, DataProcessingInOneDimension) {
  const double pairs[][4] = {{0, 1, 0.5, 1}, {0.3, 0.2, -0.4, 0.5}, {2, 0.3, 1, 0.3}, {-1, 2, 1, 0.1}};
  for (const auto& q : pairs) {
    Eigen::MatrixXd mp(1, 1), lp(1, 1), mc(1, 1), lc(1, 1);
    mp << q[0], lp << std::log(q[1]), mc << q[2], lc << std::log(q[3]);
    double coarser = 0;
    for (double w : {2.0, 1.0, 0.5, 0.25, 0.125, 0.0625}) {
      Eigen::VectorXd kl(1), tv(1), se(1), lower(1), upper(1);
      std::mt19937_64 rng(3);
      CellShiftRows(mp, lp, mc, lc, Eigen::VectorXi::Zero(1), ActionCells(w), 4000, rng, kl, tv, se, lower, upper);
      EXPECT_NEAR(lower(0), upper(0), 1e-12) << w;
      EXPECT_LE(lower(0), TvGaussian1d(q[0], q[1], q[2], q[3]) + 1e-12) << w;
      EXPECT_GE(lower(0), coarser - 1e-12) << w;
      EXPECT_NEAR(tv(0), lower(0), 4 * se(0) + 1e-9) << w;
      coarser = lower(0);
    }
    EXPECT_GT(coarser, 0.0);
  }
}

TEST(ActionCellsTest, PolicyShiftInCellsThroughTheSettings) {
  Eigen::MatrixXd mean_pi = Eigen::MatrixXd::Constant(4, 3, 0.5), log_std = Eigen::MatrixXd::Constant(4, 3, -1.0);
  Eigen::MatrixXd mean_c = Eigen::MatrixXd::Constant(4, 3, 0.7);
  Eigen::VectorXi uniform(4);
  uniform << 1, 0, 0, 1;
  PolicyShiftSettings s;
  s.action_cell = 0.1;
  std::mt19937_64 a(5), b(5);
  const PolicyShiftEstimate e1 = EstimatePolicyShiftToCollectors(mean_pi, log_std, mean_c, log_std, uniform, s, a);
  const PolicyShiftEstimate e2 = EstimatePolicyShiftToCollectors(mean_pi, log_std, mean_c, log_std, uniform, s, b);
  EXPECT_EQ(e1.tv.mean, e2.tv.mean);  // Same seed, same result.
  EXPECT_GT(e1.tv.max, e1.tv.mean);   // The uniform rows are farther than the Gaussian ones.
  EXPECT_LE(e1.tv_lower.max, e1.tv_upper.max);
  // Against the unsmoothed estimate of the same rows: never above its upper bound.
  std::mt19937_64 c(5);
  const PolicyShiftEstimate raw =
      EstimatePolicyShiftToCollectors(mean_pi, log_std, mean_c, log_std, uniform, PolicyShiftSettings{}, c);
  EXPECT_LE(e1.tv_lower.mean, raw.tv_upper.mean);
  PolicyShiftSettings both = s;
  both.resolution = 0.3;
  try {
    both.Validate();
    ADD_FAILURE() << "no error for both resolution and action_cell";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution and action_cell"), std::string::npos) << e.what();
  }
  PolicyShiftSettings wide;
  wide.action_cell = 3;
  EXPECT_THROW(wide.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace m3po::estimators
