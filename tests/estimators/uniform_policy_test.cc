#include "estimators/uniform_policy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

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
    if (std::fabs(u) < 20) {
      EXPECT_NEAR(std::exp(LogUniformPreTanhDensity(u)), UniformPreTanh(u), 1e-14);
    }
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

// The jittered law by brute force: f_s(u) = int sech^2(v)/2 N(u - v; 0, s^2) dv,
// Simpson on a range that holds the integrand's peak; sech^2 written as 1 / cosh^2,
// which keeps its tails where 1 - tanh^2 cancels to 0.
double SmoothedByQuadrature(double u, double s, int n = 400000) {
  const double lo = std::min(-30.0, u - 12.0 * s - 2.0 * s * s), hi = std::max(30.0, u + 12.0 * s);
  return Simpson([&](double v) { return 0.5 / (std::cosh(v) * std::cosh(v)) * Density(u - v, 0.0, s); }, lo, hi, n);
}

TEST(UniformPreTanhLawTest, JitteredLawIsTheConvolutionWithItsMomentsAndEntropy) {
  const UniformPreTanhLaw exact;
  EXPECT_EQ(exact.LogDensity(0.7), LogUniformPreTanhDensity(0.7));
  EXPECT_NEAR(exact.Entropy(), 2.0 - std::log(2.0), 1e-15);
  for (double s : {0.05, 0.3, 1.0, 4.0, 10.0}) {
    const UniformPreTanhLaw law(s);
    for (double u : {0.0, 0.37, -1.3, 4.0, 11.0, -25.0}) {
      const double want = SmoothedByQuadrature(u, s);
      EXPECT_NEAR(law.LogDensity(u), std::log(want), 5e-5) << "s " << s << " u " << u;
    }
    // Mass 1, mean 0, variance pi^2/12 + s^2 (independent variances add); entropy by
    // brute force, between the unjittered law's and the Gaussian's of the same variance.
    const double w = 30.0 + 12.0 * s;
    const auto f = [&](double u) { return std::exp(law.LogDensity(u)); };
    EXPECT_NEAR(Simpson(f, -w, w, 200000), 1.0, 1e-6) << s;
    EXPECT_NEAR(Simpson([&](double u) { return u * f(u); }, -w, w, 200000), 0.0, 1e-9) << s;
    const double var = M_PI * M_PI / 12.0 + s * s;
    EXPECT_NEAR(Simpson([&](double u) { return u * u * f(u); }, -w, w, 200000), var, 1e-5 * var) << s;
    const double h = -Simpson([&](double u) { return f(u) * law.LogDensity(u); }, -w, w, 200000);
    EXPECT_NEAR(law.Entropy(), h, 1e-6 * std::max(1.0, s * s)) << s;
    EXPECT_GT(law.Entropy(), 2.0 - std::log(2.0));
    EXPECT_LT(law.Entropy(), 0.5 * std::log(2.0 * M_PI * M_E * var));
  }
  EXPECT_THROW(UniformPreTanhLaw(-0.1), std::invalid_argument);
  EXPECT_THROW(UniformPreTanhLaw(10.5), std::invalid_argument);
}

// KL and TV of the jittered laws: the uniform's f_s against N(mu, sigma^2 + s^2),
// by quadrature of the brute-force f_s.
TEST(UniformPreTanhLawTest, JitteredKlAndTvMatchBruteForceAndNeverExceedTheUnjittered) {
  const double mu = 1.2, sigma = 0.2;
  std::mt19937_64 rng(11);
  double previous_tv = 1.0;
  for (double s : {0.0, 0.2, 1.0, 3.0}) {
    const UniformPreTanhLaw law(s);
    const double sj = std::sqrt(sigma * sigma + s * s);
    // f_s once at the outer rule's nodes (brute-force f_s is costly), then Simpson by hand.
    const double w = 20.0 + 8.0 * s;
    const int n = 2000;
    const double step = 2.0 * w / n;
    double want_tv = 0, want_kl = 0;
    for (int i = 0; i <= n; ++i) {
      const double u = -w + i * step, weight = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      const double qu = s == 0 ? UniformPreTanh(u) : SmoothedByQuadrature(u, s, 5000);
      const double z = (u - mu) / sj, log_p = -0.5 * z * z - std::log(sj) - 0.5 * std::log(2 * M_PI);
      want_tv += weight * 0.5 * std::fabs(std::exp(log_p) - qu);
      if (qu > 1e-300) want_kl += weight * qu * (std::log(qu) - log_p);
    }
    want_tv *= step / 3.0;
    want_kl *= step / 3.0;
    Eigen::MatrixXd mean(1, 1), log_std(1, 1);
    mean << mu;
    log_std << std::log(sj);
    Eigen::VectorXd kl(1), tv(1), se(1);
    KlUniformRows(mean, log_std, kl, law);
    EXPECT_NEAR(kl(0), want_kl, 1e-4 * std::max(1.0, want_kl)) << "s " << s;
    TvUniformMonteCarloRows(mean, log_std, 40000, rng, tv, se, law);
    EXPECT_NEAR(tv(0), want_tv, 5 * se(0) + 1e-3) << "s " << s << " want " << want_tv;
    EXPECT_LT(want_tv, previous_tv);  // Data processing: more jitter, less TV.
    previous_tv = want_tv;
  }
}

// Jitter on two Gaussian heads is exact: TV(N(m1, v1 + s^2), N(m2, v2 + s^2)).
TEST(PolicyShiftToCollectorsTest, ResolutionJittersBothPoliciesBeforeTanh) {
  const int rows = 200;
  Eigen::MatrixXd mean_pi = Eigen::MatrixXd::Constant(rows, 1, 0.3), log_std_pi = Eigen::MatrixXd::Constant(rows, 1, -2.0);
  Eigen::MatrixXd mean_c = Eigen::MatrixXd::Constant(rows, 1, 0.0), log_std_c = Eigen::MatrixXd::Constant(rows, 1, -1.5);
  PolicyShiftSettings settings;
  settings.mc_samples = 1000;
  std::mt19937_64 rng(2);
  for (double s : {0.0, 0.1, 0.5}) {
    settings.resolution = s;
    const double want = TvGaussian1d(0.3, std::sqrt(std::exp(-4.0) + s * s), 0.0, std::sqrt(std::exp(-3.0) + s * s));
    const PolicyShiftEstimate p =
        EstimatePolicyShiftToCollectors(mean_pi, log_std_pi, mean_c, log_std_c, Eigen::VectorXi::Zero(rows), settings, rng);
    EXPECT_NEAR(p.tv.mean, want, 4 * 0.5 / std::sqrt(1000.0 * rows)) << s;
    EXPECT_LE(p.tv_lower.mean, want + 1e-12) << s;
    EXPECT_GE(p.tv_upper.mean, want - 1e-12) << s;
    EXPECT_NEAR(p.kl.mean, KlGaussian1d(0.0, std::sqrt(std::exp(-3.0) + s * s), 0.3, std::sqrt(std::exp(-4.0) + s * s)),
                1e-12) << s;
  }
  settings.resolution = -1;
  try {
    EstimatePolicyShiftToCollectors(mean_pi, log_std_pi, mean_c, log_std_c, Eigen::VectorXi::Zero(rows), settings, rng);
    FAIL() << "a negative resolution was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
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
