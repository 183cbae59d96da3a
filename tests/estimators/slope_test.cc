#include "estimators/slope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace m3po::estimators {
namespace {

// eps_m' = 0.1 + 0.5 eps_pi + N(0, noise^2), eps_pi ~ U(0, 0.5): the known answer.
constexpr double kIntercept = 0.1, kSlope = 0.5;

void Draw(int n, double noise, std::mt19937_64& gen, Eigen::VectorXd& x, Eigen::VectorXd& y) {
  std::uniform_real_distribution<double> u(0.0, 0.5);
  std::normal_distribution<double> e(0.0, noise);
  x.resize(n);
  y.resize(n);
  for (int i = 0; i < n; ++i) {
    x(i) = u(gen);
    y(i) = kIntercept + kSlope * x(i) + e(gen);
  }
}

TEST(SlopeTest, ExactLineHasZeroStandardError) {
  Eigen::VectorXd x(4), y(4);
  x << 0.0, 0.1, 0.2, 0.4;
  y = (kIntercept + kSlope * x.array()).matrix();
  const SlopeFit f = FitSlope(x, y);
  EXPECT_NEAR(kSlope, f.slope, 1e-14);
  EXPECT_NEAR(kIntercept, f.intercept, 1e-14);
  EXPECT_NEAR(0.0, f.slope_std_error, 1e-7);
  EXPECT_NEAR(1.0, f.r_squared, 1e-12);
}

TEST(SlopeTest, RecoversTheSlopeWithinItsStandardError) {
  std::mt19937_64 gen(1);
  Eigen::VectorXd x, y;
  Draw(60, 0.02, gen, x, y);
  const SlopeFit f = FitSlope(x, y);
  EXPECT_NEAR(kSlope, f.slope, 4.0 * f.slope_std_error);
  EXPECT_NEAR(kIntercept, f.intercept, 4.0 * f.intercept_std_error);
  // Theory: SE = noise / sqrt(Sxx), Sxx ~ n var(U(0, .5)) = 60 / 48; the
  // estimated sigma is within ~30% of 0.02 at 58 degrees of freedom.
  EXPECT_NEAR(0.02, f.residual_std, 0.006);
  const double sxx = (x.array() - x.mean()).square().sum();
  EXPECT_NEAR(0.02 / std::sqrt(sxx), f.slope_std_error, 0.3 * 0.02 / std::sqrt(sxx));
}

TEST(SlopeTest, StandardErrorsCoverAboutNinetyFivePercent) {
  std::mt19937_64 gen(2);
  Eigen::VectorXd x, y;
  const int trials = 1000;
  int ols = 0, wls = 0;
  for (int t = 0; t < trials; ++t) {
    Draw(30, 0.05, gen, x, y);
    const SlopeFit f = FitSlope(x, y);
    // t(28) 97.5% quantile is 2.048.
    ols += std::fabs(f.slope - kSlope) <= 2.048 * f.slope_std_error;
    const SlopeFit w = FitSlopeWeighted(x, y, Eigen::VectorXd::Constant(30, 0.05));
    wls += std::fabs(w.slope - kSlope) <= kZ95 * w.slope_std_error;  // known variance: normal
  }
  // Binomial(1000, 0.95): sd 6.9; accept +-3.6 sd.
  EXPECT_GE(ols, 925);
  EXPECT_LE(ols, 975);
  EXPECT_GE(wls, 925);
  EXPECT_LE(wls, 975);
}

TEST(SlopeTest, WeightedFitDownweightsNoisyPoints) {
  // Two wild points with huge stated errors barely move the weighted fit.
  Eigen::VectorXd x(6), y(6), se(6);
  x << 0.0, 0.1, 0.2, 0.3, 0.4, 0.25;
  y = (kIntercept + kSlope * x.array()).matrix();
  y(5) += 5.0;
  se << 0.01, 0.01, 0.01, 0.01, 0.01, 1e4;
  const SlopeFit w = FitSlopeWeighted(x, y, se);
  EXPECT_NEAR(kSlope, w.slope, 1e-6);
  EXPECT_GT(std::fabs(FitSlope(x, y).slope - kSlope), 0.5);
}

TEST(SlopeTest, RejectsUnidentifiableOrBadInput) {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(5, 0.2), y = Eigen::VectorXd::LinSpaced(5, 0, 1);
  EXPECT_THROW(FitSlope(x, y), std::invalid_argument);
  EXPECT_THROW(FitSlope(y.head(2), y.head(2)), std::invalid_argument);
  EXPECT_THROW(FitSlope(y, y.head(4)), std::invalid_argument);
  EXPECT_THROW(FitSlopeWeighted(y, y, Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

}  // namespace
}  // namespace m3po::estimators

namespace m3po::estimators {
namespace {

TEST(SlopeWindowTest, KeepsTheLatestPointsAndFitsThem) {
  SlopeWindowSettings s;
  s.capacity = 5;
  SlopeWindow w(s);
  EXPECT_TRUE(std::isnan(w.Fit().slope));  // nothing yet
  // Old regime slope 2, then slope 0.5: after 5 new points only the new regime remains.
  for (int i = 0; i < 5; ++i) w.Add(0.1 * i, 2.0 * 0.1 * i);
  EXPECT_NEAR(2.0, w.Fit().slope, 1e-12);
  w.Add(std::nan(""), 1.0);  // skipped
  for (int i = 0; i < 5; ++i) w.Add(0.1 * i, 0.1 + 0.5 * 0.1 * i);
  EXPECT_EQ(5, w.size());
  EXPECT_NEAR(0.5, w.Fit().slope, 1e-12);
  w.Reset();
  w.Add(0.1, 0.2);
  w.Add(0.1, 0.3);
  w.Add(0.1, 0.4);
  const SlopeFit f = w.Fit();  // constant eps_pi: not identifiable, nan rather than a throw
  EXPECT_EQ(3, f.n);
  EXPECT_TRUE(std::isnan(f.slope));
  EXPECT_THROW(SlopeWindow(SlopeWindowSettings{2, false}), std::invalid_argument);
}

TEST(SlopeWindowTest, WeightedWhenEveryPointHasAStdError) {
  SlopeWindowSettings s;
  s.weighted = true;
  SlopeWindow w(s);
  w.Add(0.0, 0.1, 0.01);
  w.Add(0.1, 0.15, 0.01);
  w.Add(0.2, 0.2, 0.01);
  w.Add(0.15, 3.0, 1e4);  // an outlier with a huge stated error
  EXPECT_NEAR(0.5, w.Fit().slope, 1e-4);
}

// The slope is nan unless eps_pi spreads over more than three of its standard
// errors: here the points lie on an exact line, so only the rule can make it nan.
TEST(SlopeWindowTest, NanUnlessEpsPiSpreadsBeyondThreeStandardErrors) {
  const auto fit = [](double spread, double eps_pi_se) {
    SlopeWindow w;
    for (int i = 0; i < 5; ++i) {
      const double x = 0.5 + spread * i / 4.0;
      w.Add(x, kIntercept + kSlope * x, 0.01, eps_pi_se);
    }
    return w.Fit();
  };
  EXPECT_TRUE(std::isnan(fit(0.029, 0.01).slope));      // range 0.029 <= 3 x 0.01
  EXPECT_TRUE(std::isnan(fit(0.029, 0.01).slope_std_error));
  EXPECT_NEAR(fit(0.031, 0.01).slope, kSlope, 1e-9);    // range 0.031 > 3 x 0.01
  EXPECT_NEAR(fit(0.029, Summary::kNan).slope, kSlope, 1e-9);  // no standard error: not held to it
  // The standard errors' root mean square is the scale: 0.02 and 0 give sqrt(0.0002) = 0.01414.
  SlopeWindow w;
  for (int i = 0; i < 4; ++i) {
    const double x = 0.5 + 0.0420 * i / 3.0;
    w.Add(x, kIntercept + kSlope * x, 0.01, i % 2 ? 0.02 : 0.0);
  }
  EXPECT_TRUE(std::isnan(w.Fit().slope));  // 0.0420 <= 3 x 0.01414 = 0.04243
  SlopeWindowSettings loose;
  loose.min_spread_std_errors = 2.0;
  SlopeWindow v(loose);
  for (int i = 0; i < 4; ++i) {
    const double x = 0.5 + 0.0420 * i / 3.0;
    v.Add(x, kIntercept + kSlope * x, 0.01, i % 2 ? 0.02 : 0.0);
  }
  EXPECT_NEAR(v.Fit().slope, kSlope, 1e-9);  // 0.0420 > 2 x 0.01414
  loose.min_spread_std_errors = -1.0;
  EXPECT_THROW(loose.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace m3po::estimators
