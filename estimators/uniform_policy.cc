#include "estimators/uniform_policy.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace m3po::estimators {

double LogUniformPreTanhDensity(double u) {
  // log sech(u) = log 2 - |u| - log1p(exp(-2 |u|)).
  const double a = std::fabs(u);
  return std::log(2.0) - 2.0 * a - 2.0 * std::log1p(std::exp(-2.0 * a));
}

void UniformPreTanhLaw::CheckResolution(double resolution) {
  if (!(resolution >= 0.0 && resolution <= kMaxResolution)) {
    std::ostringstream msg;
    msg << "resolution must be in [0, " << kMaxResolution << "] (pre-tanh units), got " << resolution;
    throw std::invalid_argument(msg.str());
  }
}

UniformPreTanhLaw::UniformPreTanhLaw(double resolution) : s_(resolution), entropy_(2.0 - std::log(2.0)) {
  CheckResolution(resolution);
  if (s_ == 0.0) return;
  // f_s is even: tabulate u >= 0 out to 20 + 8 s, where f_s < e^-40 (the logistic's
  // tails e^-2|u| shifted by the jitter), with a step the curvature bound allows.
  step_ = 0.0025 * std::max(1.0, s_);
  const int n = static_cast<int>(std::ceil((20.0 + 8.0 * s_) / step_)) + 1;
  log_f_.resize(static_cast<size_t>(n));
  const double inv_sqrt_2pi = 1.0 / std::sqrt(2.0 * M_PI);
  if (s_ < 0.4) {
    // f_s(u) = E_z[sech^2(u - s z) / 2], z ~ N(0, 1): trapezoid on [-10, 10].
    const double h = 0.05;
    for (int j = 0; j < n; ++j) {
      const double u = j * step_;
      double f = 0.0;
      for (double z = -10.0; z <= 10.0 + 1e-12; z += h)
        f += std::exp(-0.5 * z * z + LogUniformPreTanhDensity(u - s_ * z));
      log_f_[static_cast<size_t>(j)] = std::log(f * h * inv_sqrt_2pi);
    }
  } else {
    // f_s(u) = int sech^2(v) / 2 N(u - v; 0, s^2) dv: trapezoid in v over a range that
    // holds the integrand's peak (v = u - 2 s^2 in the tails) for every tabulated u.
    const double h = 0.05, v_max = 25.0 + 8.0 * s_;
    std::vector<double> v, log_w;
    for (double x = -v_max; x <= v_max + 1e-12; x += h) {
      v.push_back(x);
      log_w.push_back(LogUniformPreTanhDensity(x));
    }
    const double inv_2s2 = 0.5 / (s_ * s_);
    for (int j = 0; j < n; ++j) {
      const double u = j * step_;
      double f = 0.0;
      for (size_t k = 0; k < v.size(); ++k) f += std::exp(log_w[k] - (u - v[k]) * (u - v[k]) * inv_2s2);
      log_f_[static_cast<size_t>(j)] = std::log(f * h * inv_sqrt_2pi / s_);
    }
  }
  // H = -2 int_0^inf f log f (trapezoid; the rest of the tail is below e^-40).
  double h_sum = 0.0;
  for (int j = 0; j < n; ++j) {
    const double lf = log_f_[static_cast<size_t>(j)];
    h_sum += (j == 0 || j == n - 1 ? 0.5 : 1.0) * std::exp(lf) * lf;
  }
  entropy_ = -2.0 * h_sum * step_;
}

double UniformPreTanhLaw::LogDensity(double u) const {
  if (s_ == 0.0) return LogUniformPreTanhDensity(u);
  const double a = std::fabs(u) / step_;
  const size_t last = log_f_.size() - 1;
  if (a >= static_cast<double>(last)) {
    // Beyond the grid the last slope goes on: log f_s is concave, so this decays a little
    // slower than f_s, where the law has less than e^-40 of its mass.
    return log_f_[last] + (log_f_[last] - log_f_[last - 1]) * (a - static_cast<double>(last));
  }
  const size_t j = static_cast<size_t>(a);
  const double t = a - static_cast<double>(j);
  return (1.0 - t) * log_f_[j] + t * log_f_[j + 1];
}

void KlUniformRows(const MatrixRef& mean, const MatrixRef& log_std, Eigen::Ref<Eigen::VectorXd> kl,
                   const UniformPreTanhLaw& law) {
  CheckSameShape(mean, "mean", log_std, "log_std");
  CheckOutput(kl.size(), mean.rows(), "kl");
  const double s = law.resolution();
  const double constant = 0.5 * std::log(2.0 * M_PI) - law.Entropy();
  const double second_moment = M_PI * M_PI / 12.0 + s * s;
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
                             Eigen::Ref<Eigen::VectorXd> std_error, const UniformPreTanhLaw& law) {
  CheckSameShape(mean, "mean", log_std, "log_std");
  CheckMonteCarloOutputs(mean.rows(), tv.size(), std_error.size(), samples);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
  const double jitter = law.resolution();
  for (Eigen::Index i = 0; i < mean.rows(); ++i) {
    MonteCarloMean g;
    for (int s = 0; s < samples; ++s) {
      // L(x) = log p(x) - log q(x), p the Gaussian, q the uniform's pre-tanh law.
      double l_at_p = 0.0, l_at_q = 0.0;
      for (Eigen::Index d = 0; d < mean.cols(); ++d) {
        const double mu = mean(i, d), ls = log_std(i, d), inv_sigma = std::exp(-ls);
        const double z = normal(rng);
        const double x_p = mu + std::exp(ls) * z;
        l_at_p += -0.5 * z * z - ls - half_log_2pi - law.LogDensity(x_p);
        // x_q = atanh(2 v - 1) = log(v / (1 - v)) / 2, v uniform in (0, 1) (never 0 or 1),
        // plus the jitter.
        const double v = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
        double x_q = 0.5 * std::log(v / (1.0 - v));
        if (jitter > 0.0) x_q += jitter * normal(rng);
        const double zq = (x_q - mu) * inv_sigma;
        l_at_q += -0.5 * zq * zq - ls - half_log_2pi - law.LogDensity(x_q);
      }
      g.Add(TvPairTerm(l_at_p, l_at_q));
    }
    tv(i) = g.mean();
    std_error(i) = g.std_error();
  }
}

}  // namespace m3po::estimators
