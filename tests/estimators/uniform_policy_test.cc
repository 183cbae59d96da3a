#include "estimators/uniform_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimators/policy_shift.h"
#include "quadrature.h"

namespace m3po::estimators {
namespace {

using testing::Density;
using testing::Simpson;

// The uniform policy's pre-tanh density, from its definition: U(-1, 1) pushed
// through atanh has density (1/2) d tanh(u)/du = (1 - tanh(u)^2) / 2.
double UniformPreTanh(double u) { return 0.5 * (1.0 - std::tanh(u) * std::tanh(u)); }

// Brute-force TV and KL(U || N) in one dimension on [-30, 30] (both densities
// are below 1e-25 outside for the sigmas used).
double TvByQuadrature(double mu, double sigma) {
  return 0.5 * Simpson([&](double u) { return std::fabs(Density(u, mu, sigma) - UniformPreTanh(u)); }, -30, 30, 200000);
}

TEST(UniformPolicyTest, PreTanhDensityIsTheUniformsPushForward) {
  for (double u : {-40.0, -3.0, -0.2, 0.0, 0.7, 5.0}) {
    if (std::fabs(u) < 20) EXPECT_NEAR(std::exp(LogUniformPreTanhDensity(u)), UniformPreTanh(u), 1e-14);
  }
  // log(sech^2(40) / 2) = log 2 - 80 - 2 log1p(e^-80): stable where tanh rounds to 1.
  EXPECT_NEAR(LogUniformPreTanhDensity(-40.0), std::log(2.0) - 80.0, 1e-12);
  EXPECT_NEAR(Simpson([](double u) { return std::exp(LogUniformPreTanhDensity(u)); }, -40, 40, 100000), 1.0, 1e-10);
}

TEST(UniformPolicyTest, KlMatchesBruteForceIntegration) {
  Eigen::MatrixXd mean(3, 1), log_std(3, 1);
  mean << 0.0, 1.5, -0.3;
  log_std << 0.0, -1.0, 0.8;
  Eigen::VectorXd kl(3);
  KlUniformRows(mean, log_std, kl);
  for (int i = 0; i < 3; ++i) {
    const double mu = mean(i, 0), sigma = std::exp(log_std(i, 0));
    const double want = Simpson(
        [&](double u) {
          // log N(u; mu, sigma^2) written out: the density itself underflows in the tails.
          const double z = (u - mu) / sigma, log_p = -0.5 * z * z - std::log(sigma) - 0.5 * std::log(2 * M_PI);
          const double q = UniformPreTanh(u);
          return q > 0 ? q * (std::log(q) - log_p) : 0.0;
        },
        -30, 30, 200000);
    EXPECT_NEAR(kl(i), want, 1e-8) << "row " << i;
  }
  // Two dimensions add.
  Eigen::MatrixXd m2(1, 2), l2(1, 2);
  m2 << 0.0, 1.5;
  l2 << 0.0, -1.0;
  Eigen::VectorXd kl2(1);
  KlUniformRows(m2, l2, kl2);
  EXPECT_NEAR(kl2(0), kl(0) + kl(1), 1e-12);
}

TEST(UniformPolicyTest, MonteCarloTvMatchesBruteForceIn1dAnd2d) {
  std::mt19937_64 rng(3);
  const int samples = 40000;
  Eigen::MatrixXd mean(3, 1), log_std(3, 1);
  mean << 0.0, 2.0, -0.5;
  log_std << -0.4, -2.0, 0.5;
  Eigen::VectorXd tv(3), se(3);
  TvUniformMonteCarloRows(mean, log_std, samples, rng, tv, se);
  for (int i = 0; i < 3; ++i) {
    const double want = TvByQuadrature(mean(i, 0), std::exp(log_std(i, 0)));
    EXPECT_LE(se(i), 0.5 / std::sqrt(samples));
    EXPECT_NEAR(tv(i), want, 5 * se(i) + 1e-4) << "row " << i << " want " << want;
  }
  // 2-D: brute force on a product grid of the joint densities.
  const double mu[2] = {0.3, -1.0}, sigma[2] = {0.6, 0.3};
  const int n = 1200;
  const double lo = -12, hi = 12, h = (hi - lo) / n;
  double want = 0;
  for (int a = 0; a < n; ++a) {
    const double u = lo + (a + 0.5) * h;
    for (int b = 0; b < n; ++b) {
      const double v = lo + (b + 0.5) * h;
      want += std::fabs(Density(u, mu[0], sigma[0]) * Density(v, mu[1], sigma[1]) - UniformPreTanh(u) * UniformPreTanh(v));
    }
  }
  want *= 0.5 * h * h;
  Eigen::MatrixXd m2(1, 2), l2(1, 2);
  m2 << mu[0], mu[1];
  l2 << std::log(sigma[0]), std::log(sigma[1]);
  Eigen::VectorXd tv2(1), se2(1);
  TvUniformMonteCarloRows(m2, l2, samples, rng, tv2, se2);
  EXPECT_NEAR(tv2(0), want, 5 * se2(0) + 1e-3) << "want " << want;
}

// Known collectors: histories collected by the uniform policy and by a
// Gaussian one, pi_phi Gaussian; every row's TV is known by quadrature
// (uniform) or in closed form (equal-variance Gaussians: 2 Phi(|dmu| / 2 sigma) - 1).
TEST(PolicyShiftToCollectorsTest, MeanIsTheMeanOfEachRowsTvToItsOwnCollector) {
  const int rows = 400;
  Eigen::MatrixXd mean_pi(rows, 1), log_std_pi(rows, 1), mean_c(rows, 1), log_std_c(rows, 1);
  Eigen::VectorXi uniform(rows);
  double want = 0;
  const double tv_uniform = TvByQuadrature(0.5, std::exp(-1.0));
  for (int i = 0; i < rows; ++i) {
    mean_pi(i, 0) = 0.5;
    log_std_pi(i, 0) = -1.0;
    uniform(i) = i % 4 == 0;  // A quarter uniform, as after the first random steps.
    mean_c(i, 0) = uniform(i) ? 1e9 : 0.5 + 0.2 * (i % 3);  // uniform rows' Gaussians are not read.
    log_std_c(i, 0) = -1.0;
    want += uniform(i) ? tv_uniform : 2.0 * NormalCdf(0.2 * (i % 3) / (2.0 * std::exp(-1.0))) - 1.0;
  }
  want /= rows;
  PolicyShiftSettings settings;
  settings.mc_samples = 2000;
  std::mt19937_64 rng(5);
  const PolicyShiftEstimate p =
      EstimatePolicyShiftToCollectors(mean_pi, log_std_pi, mean_c, log_std_c, uniform, settings, rng);
  EXPECT_NEAR(p.tv.mean, want, 4 * 0.5 / std::sqrt(settings.mc_samples * rows / 4.0)) << "want " << want;
  EXPECT_LE(p.tv_lower.mean, want + 1e-12);
  EXPECT_GE(p.tv_upper.mean, want - 1e-3);
  EXPECT_LE(p.tv_upper.max, 1.0);
}

TEST(PolicyShiftToCollectorsTest, WithoutUniformRowsItIsEstimatePolicyShift) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(20, 3), b = 0.3 * Eigen::MatrixXd::Random(20, 3);
  Eigen::MatrixXd c = Eigen::MatrixXd::Random(20, 3), d = 0.3 * Eigen::MatrixXd::Random(20, 3);
  std::mt19937_64 r1(9), r2(9);
  const PolicyShiftEstimate x = EstimatePolicyShift(a, b, c, d, {}, r1);
  const PolicyShiftEstimate y = EstimatePolicyShiftToCollectors(a, b, c, d, Eigen::VectorXi::Zero(20), {}, r2);
  EXPECT_EQ(x.tv.mean, y.tv.mean);
  EXPECT_EQ(x.tv.quantile, y.tv.quantile);
  EXPECT_EQ(x.kl.mean, y.kl.mean);
  EXPECT_EQ(x.tv_upper.mean, y.tv_upper.mean);
  EXPECT_THROW(EstimatePolicyShiftToCollectors(a, b, c, d, Eigen::VectorXi::Zero(19), {}, r2), std::invalid_argument);
}

// The argument that makes the collectors' mean TV a bound (docs/estimators.md):
// at a history collected half by pi_1 and half by pi_2, TV(pi_phi, mixture) <=
// (TV(pi_phi, pi_1) + TV(pi_phi, pi_2)) / 2, checked by quadrature on a case
// where it is strict (pi_1 and pi_2 on either side of pi_phi).
TEST(PolicyShiftToCollectorsTest, TvToTheMixtureIsAtMostTheMeanTvToItsComponents) {
  const auto phi = [](double u) { return Density(u, 0.0, 0.5); };
  const auto p1 = [](double u) { return Density(u, 1.0, 0.5); };
  const auto p2 = [](double u) { return UniformPreTanh(u); };
  const auto tv = [](const std::function<double(double)>& f, const std::function<double(double)>& g) {
    return 0.5 * Simpson([&](double u) { return std::fabs(f(u) - g(u)); }, -30, 30, 200000);
  };
  const double to_mixture = tv(phi, [&](double u) { return 0.5 * (p1(u) + p2(u)); });
  const double mean_to_components = 0.5 * (tv(phi, p1) + tv(phi, p2));
  EXPECT_LT(to_mixture, mean_to_components - 0.01);
}

}  // namespace
}  // namespace m3po::estimators
