// Divergences between diagonal Gaussians, row by row: the building block of
// every estimator in this folder (policies and models both output a mean and
// a log-std per dimension).
//
// Shapes: every matrix is (rows x dims), one Gaussian per row; outputs are
// (rows) vectors, preallocated by the caller. Squashed policies: tanh is a
// bijection, so KL and TV of tanh(X) and tanh(Y) equal those of X and Y; pass
// the pre-tanh means and log-stds.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Core>

namespace m3po::estimators {

using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

// Standard normal CDF, accurate in both tails (erfc based).
double NormalCdf(double x);

// KL(N(mu_p, sigma_p^2) || N(mu_q, sigma_q^2)) in nats, 1-D.
double KlGaussian1d(double mu_p, double sigma_p, double mu_q, double sigma_q);

// Exact total variation between two 1-D Gaussians. Equal variances:
// 2 Phi(|mu_p - mu_q| / (2 sigma)) - 1; otherwise from the two crossing points
// of the densities (sum of CDF differences over the three regions).
double TvGaussian1d(double mu_p, double sigma_p, double mu_q, double sigma_q);

// The KL's bounds on the TV of the same pair: min(sqrt(kl / 2) (Pinsker),
// sqrt(1 - exp(-kl)) (Bretagnolle-Huber)), kl >= 0 in nats, either direction.
inline double TvUpperFromKl(double kl) { return std::min(std::sqrt(0.5 * kl), std::sqrt(-std::expm1(-kl))); }

// The Monte Carlo TV estimators' terms: TV = E_m[|p - q| / (p + q)] with
// m = (p + q) / 2, sampled as g = (|tanh(L_p / 2)| + |tanh(L_q / 2)|) / 2, L_p and
// L_q the log ratio log p - log q at a draw from p and one from q; g in [0, 1].
inline double TvPairTerm(double l_at_p, double l_at_q) {
  return 0.5 * (std::fabs(std::tanh(0.5 * l_at_p)) + std::fabs(std::tanh(0.5 * l_at_q)));
}

// Mean and standard error (sample sd / sqrt(n), n >= 2) of one row's terms.
class MonteCarloMean {
 public:
  void Add(double g) {
    sum_ += g;
    sum_sq_ += g * g;
    ++n_;
  }
  double mean() const { return sum_ / n_; }
  double std_error() const {
    const double n = n_, m = mean();
    return std::sqrt(std::max(0.0, (sum_sq_ - n * m * m) / (n - 1.0)) / n);
  }

 private:
  double sum_ = 0.0, sum_sq_ = 0.0;
  int n_ = 0;
};

// Throws std::invalid_argument unless the four matrices have the same shape,
// at least one row and one column, and finite entries. `what` names the
// caller's parameters in the message ("mean_pi", ...).
void CheckSameShape(const MatrixRef& a, const char* a_name, const MatrixRef& b,
                    const char* b_name);
void CheckFinite(const MatrixRef& a, const char* name);
// Throws std::invalid_argument naming the output unless size == rows.
void CheckOutput(Eigen::Index size, Eigen::Index rows, const char* name);
// The Monte Carlo TV functions' outputs (one entry per row each) and samples >= 2.
void CheckMonteCarloOutputs(Eigen::Index rows, Eigen::Index tv_size, Eigen::Index std_error_size, int samples);

// Per row: KL(p || q), summed over dimensions.
void KlRows(const MatrixRef& mean_p, const MatrixRef& log_std_p, const MatrixRef& mean_q,
            const MatrixRef& log_std_q, Eigen::Ref<Eigen::VectorXd> kl);

// Per row: Bhattacharyya coefficient BC = int sqrt(p q) in (0, 1], the
// product of the per-dimension coefficients. Squared Hellinger H^2 = 1 - BC.
void BhattacharyyaRows(const MatrixRef& mean_p, const MatrixRef& log_std_p,
                       const MatrixRef& mean_q, const MatrixRef& log_std_q,
                       Eigen::Ref<Eigen::VectorXd> bc);

// Closed-form bounds lower <= TV(p, q) <= upper, per row. Both are exact for
// one dimension. With TV_i the exact TV of dimension i's marginals:
//   lower = max(1 - BC, max_i TV_i)                  (Hellinger; data processing)
//   upper = min(sqrt(1 - BC^2), 1 - prod_i (1 - TV_i),  (Hellinger; product coupling)
//               sqrt(KL_min / 2), sqrt(1 - exp(-KL_min)))  (Pinsker; Bretagnolle-Huber)
// where KL_min is the smaller of the two KL directions (TV is symmetric).
void TvBoundsRows(const MatrixRef& mean_p, const MatrixRef& log_std_p, const MatrixRef& mean_q,
                  const MatrixRef& log_std_q, Eigen::Ref<Eigen::VectorXd> lower,
                  Eigen::Ref<Eigen::VectorXd> upper);

// Monte Carlo TV per row, unbiased, with its standard error. Uses
// TV = E_m[|p - q| / (p + q)], m = (p + q) / 2, stratified: for each of
// `samples` standard normal draws z, x_p = mu_p + sigma_p z and
// x_q = mu_q + sigma_q z, and the pair average
// g = (|tanh(L(x_p)/2)| + |tanh(L(x_q)/2)|) / 2 with L = log p - log q.
// E[g] = TV, g in [0, 1], so std_error = sd(g) / sqrt(samples) <= 0.5 / sqrt(samples).
// Consumes rows * samples * dims normals from rng; samples >= 2. The standard
// error is the sample one: when the TV is within about 1/samples of 0 or 1 the
// draws rarely see the other region and it understates the error (the
// estimate is then off by up to ~1/samples); TvBoundsRows is tight there.
void TvMonteCarloRows(const MatrixRef& mean_p, const MatrixRef& log_std_p,
                      const MatrixRef& mean_q, const MatrixRef& log_std_q, int samples,
                      std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> tv,
                      Eigen::Ref<Eigen::VectorXd> std_error);

}  // namespace m3po::estimators
