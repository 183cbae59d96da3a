// The uniform random policy of the first exploration steps, seen from a
// tanh-squashed Gaussian policy: U((-1, 1)^d) in the policy's tanh space
// (the action box scaled affinely) is, before tanh, the product of d logistic
// distributions of scale 1/2, with density prod_d sech^2(u_d) / 2. tanh is a
// bijection, so KL and TV against a pre-tanh Gaussian N(mu, diag(sigma^2))
// are those of the two pre-tanh laws (as in gaussian.h).
//
// Shapes: mean and log_std (rows x dims), one Gaussian per row; outputs are
// (rows) vectors, preallocated by the caller.
#pragma once

#include <random>
#include <vector>

#include "estimators/gaussian.h"

namespace m3po::estimators {

// log of the pre-tanh density of the uniform policy at u, one dimension:
// log(sech^2(u) / 2), stable for large |u|.
double LogUniformPreTanhDensity(double u);

// The uniform policy's pre-tanh law seen through N(0, s^2) jitter of the
// pre-tanh action (resolution s; s = 0 is the law itself): per dimension the
// density f_s = (sech^2 / 2) * N(0, s^2), mean 0, variance pi^2 / 12 + s^2.
// For s > 0, log f_s is tabulated once on a grid (trapezoid quadrature of the
// convolution, accurate to ~1e-6 relative) and interpolated linearly (error
// below 3e-5 in log f_s: |(log f_s)''| <= 2); beyond the grid, where f_s
// holds less than e^-40 of its mass, it goes on with the grid's last slope.
class UniformPreTanhLaw {
 public:
  static constexpr double kMaxResolution = 10.0;  // Pre-tanh units: tanh(10) = 1 - 4e-9.

  // Throws std::invalid_argument unless 0 <= resolution <= kMaxResolution
  // (CheckResolution).
  explicit UniformPreTanhLaw(double resolution = 0.0);
  // The one range check of a pre-tanh resolution, for the law and for the
  // settings that will build one (PolicyShiftSettings::Validate): throws
  // std::invalid_argument naming "resolution" and the range.
  static void CheckResolution(double resolution);

  double resolution() const { return s_; }
  double LogDensity(double u) const;
  // Differential entropy of one dimension, nats (s = 0: 2 - log 2).
  double Entropy() const { return entropy_; }

 private:
  double s_;
  double lo_ = 0, step_ = 0;  // The grid: u_j = lo_ + j step_.
  std::vector<double> log_f_;
  double entropy_;
};

// Per row: KL(U || N(mean, diag(exp(log_std)^2))), nats, U the `law`. Per
// dimension, with E_U[u] = 0, E_U[u^2] = pi^2 / 12 + s^2 (logistic of scale 1/2,
// plus the jitter) and the law's entropy H (log(1/2) + 2 at s = 0):
//   KL_d = log sigma + (pi^2 / 12 + s^2 + mu^2) / (2 sigma^2) + log(2 pi) / 2 - H,
// closed form at s = 0. For the KL between the two laws seen through the same
// jitter, pass the jittered Gaussian's log-std (log sqrt(sigma^2 + s^2)).
void KlUniformRows(const MatrixRef& mean, const MatrixRef& log_std, Eigen::Ref<Eigen::VectorXd> kl,
                   const UniformPreTanhLaw& law = UniformPreTanhLaw());

// Monte Carlo TV per row between N(mean, diag(sigma^2)) and U (the `law`),
// unbiased, with its standard error: TV = E_m[|p - q| / (p + q)],
// m = (p + q) / 2, each of `samples` draws a pair x_p ~ N, x_q ~ U (pre-tanh)
// and averages |tanh(L/2)| at both (L = log p - log q), as TvMonteCarloRows
// does. Consumes rows * samples * dims normals and as many uniforms from rng
// (and as many normals again for the jitter when s > 0); samples >= 2.
void TvUniformMonteCarloRows(const MatrixRef& mean, const MatrixRef& log_std, int samples,
                             std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> tv,
                             Eigen::Ref<Eigen::VectorXd> std_error,
                             const UniformPreTanhLaw& law = UniformPreTanhLaw());

}  // namespace m3po::estimators
