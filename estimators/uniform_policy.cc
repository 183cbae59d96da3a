#include "estimators/uniform_policy.h"

#include <algorithm>
#include <cmath>

namespace m3po::estimators {

double LogUniformPreTanhDensity(double u) {
  // log sech(u) = log 2 - |u| - log1p(exp(-2 |u|)).
  const double a = std::fabs(u);
  return std::log(2.0) - 2.0 * a - 2.0 * std::log1p(std::exp(-2.0 * a));
}

void KlUniformRows(const MatrixRef& mean, const MatrixRef& log_std, Eigen::Ref<Eigen::VectorXd> kl) {
  CheckSameShape(mean, "mean", log_std, "log_std");
  CheckOutput(kl.size(), mean.rows(), "kl");
  const double constant = 0.5 * std::log(2.0 * M_PI) - 2.0 + std::log(2.0);
  const double second_moment = M_PI * M_PI / 12.0;
  for (Eigen::Index i = 0; i < mean.rows(); ++i) {
    double sum = 0.0;
    for (Eigen::Index d = 0; d < mean.cols(); ++d) {
      const double mu = mean(i, d), ls = log_std(i, d);
      sum += ls + 0.5 * (second_moment + mu * mu) * std::exp(-2.0 * ls) + constant;
    }
    kl(i) = std::max(0.0, sum);
  }
}

void TvUniformMonteCarloRows(const MatrixRef& mean, const MatrixRef& log_std, int samples,
                             std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> tv,
                             Eigen::Ref<Eigen::VectorXd> std_error) {
  CheckSameShape(mean, "mean", log_std, "log_std");
  CheckMonteCarloOutputs(mean.rows(), tv.size(), std_error.size(), samples);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
  for (Eigen::Index i = 0; i < mean.rows(); ++i) {
    double sum = 0.0, sum_sq = 0.0;
    for (int s = 0; s < samples; ++s) {
      // L(x) = log p(x) - log q(x), p the Gaussian, q the uniform's pre-tanh law.
      double l_at_p = 0.0, l_at_q = 0.0;
      for (Eigen::Index d = 0; d < mean.cols(); ++d) {
        const double mu = mean(i, d), ls = log_std(i, d), inv_sigma = std::exp(-ls);
        const double z = normal(rng);
        const double x_p = mu + std::exp(ls) * z;
        l_at_p += -0.5 * z * z - ls - half_log_2pi - LogUniformPreTanhDensity(x_p);
        // x_q = atanh(2 v - 1) = log(v / (1 - v)) / 2, v uniform in (0, 1) (never 0 or 1).
        const double v = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
        const double x_q = 0.5 * std::log(v / (1.0 - v));
        const double zq = (x_q - mu) * inv_sigma;
        l_at_q += -0.5 * zq * zq - ls - half_log_2pi - LogUniformPreTanhDensity(x_q);
      }
      const double g = 0.5 * (std::fabs(std::tanh(0.5 * l_at_p)) + std::fabs(std::tanh(0.5 * l_at_q)));
      sum += g;
      sum_sq += g * g;
    }
    const double n = samples;
    const double m = sum / n;
    tv(i) = m;
    std_error(i) = std::sqrt(std::max(0.0, (sum_sq - n * m * m) / (n - 1.0)) / n);
  }
}

}  // namespace m3po::estimators
