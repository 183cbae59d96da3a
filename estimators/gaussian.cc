#include "estimators/gaussian.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace m3po::estimators {
namespace {

void CheckFour(const MatrixRef& mean_p, const MatrixRef& log_std_p, const MatrixRef& mean_q,
               const MatrixRef& log_std_q) {
  CheckSameShape(mean_p, "mean_p", log_std_p, "log_std_p");
  CheckSameShape(mean_p, "mean_p", mean_q, "mean_q");
  CheckSameShape(mean_p, "mean_p", log_std_q, "log_std_q");
}

// Per-dimension TV of a pair with the CDF difference at x.
double CdfDiff(double x, double mu_p, double sigma_p, double mu_q, double sigma_q) {
  return NormalCdf((x - mu_p) / sigma_p) - NormalCdf((x - mu_q) / sigma_q);
}

}  // namespace

void CheckOutput(Eigen::Index size, Eigen::Index rows, const char* name) {
  if (size != rows) {
    std::ostringstream msg;
    msg << name << " must have one entry per row (" << rows << "), got " << size;
    throw std::invalid_argument(msg.str());
  }
}

void CheckMonteCarloOutputs(Eigen::Index rows, Eigen::Index tv_size, Eigen::Index std_error_size, int samples) {
  CheckOutput(tv_size, rows, "tv");
  CheckOutput(std_error_size, rows, "std_error");
  if (samples < 2) {
    throw std::invalid_argument("samples must be an integer >= 2 (Monte Carlo draws per row), got " +
                                std::to_string(samples));
  }
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double KlGaussian1d(double mu_p, double sigma_p, double mu_q, double sigma_q) {
  const double r = sigma_p / sigma_q;
  const double d = (mu_p - mu_q) / sigma_q;
  return 0.5 * (r * r + d * d - 1.0) - std::log(r);
}

double TvGaussian1d(double mu_p, double sigma_p, double mu_q, double sigma_q) {
  if (!(sigma_p > 0.0) || !(sigma_q > 0.0)) {
    throw std::invalid_argument("TvGaussian1d: sigma_p and sigma_q must be > 0");
  }
  // log p(x) - log q(x) = a x^2 + b x + c; its roots are where the densities cross.
  const double ip = 1.0 / (sigma_p * sigma_p), iq = 1.0 / (sigma_q * sigma_q);
  const double a = 0.5 * (iq - ip);
  const double b = mu_p * ip - mu_q * iq;
  const double c = 0.5 * (mu_q * mu_q * iq - mu_p * mu_p * ip) + std::log(sigma_q / sigma_p);
  // Equal variances (or so close that the second root is beyond any CDF
  // resolution): one crossing at the midpoint.
  const double scale = std::max(ip, iq);
  if (std::fabs(a) <= 1e-14 * scale) {
    const double sigma = 0.5 * (sigma_p + sigma_q);
    return 2.0 * NormalCdf(std::fabs(mu_p - mu_q) / (2.0 * sigma)) - 1.0;
  }
  const double disc = std::max(0.0, b * b - 4.0 * a * c);  // > 0 when variances differ
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double x1 = q / a, x2 = q != 0.0 ? c / q : -x1;  // numerically stable pair
  if (x1 > x2) std::swap(x1, x2);
  const double d1 = CdfDiff(x1, mu_p, sigma_p, mu_q, sigma_q);
  const double d2 = CdfDiff(x2, mu_p, sigma_p, mu_q, sigma_q);
  // Half the L1 distance, region by region: (-inf, x1], (x1, x2], (x2, inf).
  const double tv = 0.5 * (std::fabs(d1) + std::fabs(d2 - d1) + std::fabs(d2));
  return std::clamp(tv, 0.0, 1.0);
}

void CheckFinite(const MatrixRef& a, const char* name) {
  if (!a.allFinite()) {
    throw std::invalid_argument(std::string(name) + " must have finite entries (found nan or inf)");
  }
}

void CheckSameShape(const MatrixRef& a, const char* a_name, const MatrixRef& b,
                    const char* b_name) {
  if (a.rows() < 1 || a.cols() < 1) {
    std::ostringstream msg;
    msg << a_name << " must have at least one row and one column, got " << a.rows() << "x"
        << a.cols();
    throw std::invalid_argument(msg.str());
  }
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    std::ostringstream msg;
    msg << b_name << " must have the shape of " << a_name << " (" << a.rows() << "x" << a.cols()
        << "), got " << b.rows() << "x" << b.cols();
    throw std::invalid_argument(msg.str());
  }
  CheckFinite(a, a_name);
  CheckFinite(b, b_name);
}

void KlRows(const MatrixRef& mean_p, const MatrixRef& log_std_p, const MatrixRef& mean_q,
            const MatrixRef& log_std_q, Eigen::Ref<Eigen::VectorXd> kl) {
  CheckFour(mean_p, log_std_p, mean_q, log_std_q);
  CheckOutput(kl.size(), mean_p.rows(), "kl");
  for (Eigen::Index i = 0; i < mean_p.rows(); ++i) {
    double sum = 0.0;
    for (Eigen::Index d = 0; d < mean_p.cols(); ++d) {
      // KL = log(s_q/s_p) + (s_p^2 + (m_p - m_q)^2) / (2 s_q^2) - 1/2, in log-std form.
      const double ls = log_std_p(i, d) - log_std_q(i, d);
      const double z = (mean_p(i, d) - mean_q(i, d)) * std::exp(-log_std_q(i, d));
      sum += 0.5 * (std::exp(2.0 * ls) + z * z - 1.0) - ls;
    }
    kl(i) = std::max(0.0, sum);
  }
}

void BhattacharyyaRows(const MatrixRef& mean_p, const MatrixRef& log_std_p,
                       const MatrixRef& mean_q, const MatrixRef& log_std_q,
                       Eigen::Ref<Eigen::VectorXd> bc) {
  CheckFour(mean_p, log_std_p, mean_q, log_std_q);
  CheckOutput(bc.size(), mean_p.rows(), "bc");
  for (Eigen::Index i = 0; i < mean_p.rows(); ++i) {
    double log_bc = 0.0;
    for (Eigen::Index d = 0; d < mean_p.cols(); ++d) {
      // Per dimension: sqrt(2 s_p s_q / (s_p^2 + s_q^2)) exp(-(m_p - m_q)^2 / (4 (s_p^2 + s_q^2))).
      const double vp = std::exp(2.0 * log_std_p(i, d)), vq = std::exp(2.0 * log_std_q(i, d));
      const double dm = mean_p(i, d) - mean_q(i, d);
      log_bc += 0.5 * (std::log(2.0) + log_std_p(i, d) + log_std_q(i, d) - std::log(vp + vq)) -
                dm * dm / (4.0 * (vp + vq));
    }
    bc(i) = std::clamp(std::exp(log_bc), 0.0, 1.0);
  }
}

void TvBoundsRows(const MatrixRef& mean_p, const MatrixRef& log_std_p, const MatrixRef& mean_q,
                  const MatrixRef& log_std_q, Eigen::Ref<Eigen::VectorXd> lower,
                  Eigen::Ref<Eigen::VectorXd> upper) {
  CheckFour(mean_p, log_std_p, mean_q, log_std_q);
  CheckOutput(lower.size(), mean_p.rows(), "lower");
  CheckOutput(upper.size(), mean_p.rows(), "upper");
  for (Eigen::Index i = 0; i < mean_p.rows(); ++i) {
    double kl_pq = 0.0, kl_qp = 0.0, log_bc = 0.0, max_tv = 0.0, log_no_diff = 0.0;
    for (Eigen::Index d = 0; d < mean_p.cols(); ++d) {
      const double sp = std::exp(log_std_p(i, d)), sq = std::exp(log_std_q(i, d));
      const double mp = mean_p(i, d), mq = mean_q(i, d);
      kl_pq += KlGaussian1d(mp, sp, mq, sq);
      kl_qp += KlGaussian1d(mq, sq, mp, sp);
      const double v = sp * sp + sq * sq;
      log_bc += 0.5 * std::log(2.0 * sp * sq / v) - (mp - mq) * (mp - mq) / (4.0 * v);
      const double tv_d = TvGaussian1d(mp, sp, mq, sq);
      max_tv = std::max(max_tv, tv_d);
      log_no_diff += std::log1p(-std::min(tv_d, 1.0 - 1e-300));
    }
    const double bc = std::clamp(std::exp(log_bc), 0.0, 1.0);
    const double kl = std::max(0.0, std::min(kl_pq, kl_qp));
    double up = std::sqrt(std::max(0.0, 1.0 - bc * bc));
    up = std::min(up, -std::expm1(log_no_diff));
    up = std::min(up, TvUpperFromKl(kl));
    double lo = std::max(1.0 - bc, max_tv);
    // Exact in 1-D: both are TvGaussian1d there; rounding must not cross them.
    if (mean_p.cols() == 1) up = lo = max_tv;
    lower(i) = std::clamp(lo, 0.0, 1.0);
    upper(i) = std::clamp(std::max(up, lo), 0.0, 1.0);
  }
}

void TvMonteCarloRows(const MatrixRef& mean_p, const MatrixRef& log_std_p,
                      const MatrixRef& mean_q, const MatrixRef& log_std_q, int samples,
                      std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> tv,
                      Eigen::Ref<Eigen::VectorXd> std_error) {
  CheckFour(mean_p, log_std_p, mean_q, log_std_q);
  CheckMonteCarloOutputs(mean_p.rows(), tv.size(), std_error.size(), samples);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Index dims = mean_p.cols();
  // Per-row affine maps z -> (x_p - mu_q) / sigma_q and z -> (x_q - mu_p) / sigma_p,
  // in buffers sized once, so the sample loop is a few multiply-adds per draw.
  Eigen::VectorXd q_shift(dims), q_scale(dims), p_shift(dims), p_scale(dims);
  for (Eigen::Index i = 0; i < mean_p.rows(); ++i) {
    double log_norm = 0.0;  // sum_d (log sigma_q - log sigma_p)
    for (Eigen::Index d = 0; d < dims; ++d) {
      const double lsp = log_std_p(i, d), lsq = log_std_q(i, d);
      const double dm = mean_p(i, d) - mean_q(i, d);
      q_shift(d) = dm * std::exp(-lsq);
      q_scale(d) = std::exp(lsp - lsq);
      p_shift(d) = -dm * std::exp(-lsp);
      p_scale(d) = std::exp(lsq - lsp);
      log_norm += lsq - lsp;
    }
    MonteCarloMean g;
    for (int s = 0; s < samples; ++s) {
      // L(x) = log p(x) - log q(x) at x_p = mu_p + sigma_p z and x_q = mu_q + sigma_q z.
      double l_at_p = log_norm, l_at_q = log_norm;
      for (Eigen::Index d = 0; d < dims; ++d) {
        const double z = normal(rng);
        const double zq_at_p = q_shift(d) + q_scale(d) * z;
        const double zp_at_q = p_shift(d) + p_scale(d) * z;
        l_at_p += 0.5 * (zq_at_p * zq_at_p - z * z);
        l_at_q += 0.5 * (z * z - zp_at_q * zp_at_q);
      }
      g.Add(TvPairTerm(l_at_p, l_at_q));
    }
    tv(i) = g.mean();
    std_error(i) = g.std_error();
  }
}

}  // namespace m3po::estimators
