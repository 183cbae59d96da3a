#include "estimators/action_cells.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace m3po::estimators {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// log Q(z) = log P(N(0, 1) > z) for z >= 0. erfc is accurate to z ~ 37; past
// that its value underflows soon, and the asymptotic series (error below 1e-8
// relative there) takes over.
double LogUpperTail(double z) {
  if (z == kInf) return -kInf;
  if (z < 37.0) return std::log(0.5 * std::erfc(z / std::sqrt(2.0)));
  const double r = 1.0 / (z * z);
  return -0.5 * z * z - std::log(z) - 0.5 * std::log(2.0 * M_PI) + std::log1p(r * (-1.0 + r * (3.0 - 15.0 * r)));
}

// log(1 - exp(d)) for d <= 0, accurate near both ends.
double Log1mExp(double d) {
  if (d == -kInf) return 0.0;
  return d > -M_LN2 ? std::log(-std::expm1(d)) : std::log1p(-std::exp(d));
}

// Q(z) for z >= 0.
double UpperTail(double z) { return z == kInf ? 0.0 : 0.5 * std::erfc(z / std::sqrt(2.0)); }

}  // namespace

double LogNormalInterval(double a, double b) {
  if (!(a < b)) {
    std::ostringstream msg;
    msg << "LogNormalInterval: need a < b, got a = " << a << ", b = " << b;
    throw std::invalid_argument(msg.str());
  }
  if (a >= 0.0) {  // Both in the upper tail: Q(a) - Q(b).
    const double la = LogUpperTail(a);
    return la + Log1mExp(LogUpperTail(b) - la);
  }
  if (b <= 0.0) {  // Both in the lower tail: Q(-b) - Q(-a).
    const double lb = LogUpperTail(-b);
    return lb + Log1mExp(LogUpperTail(-a) - lb);
  }
  return std::log1p(-(UpperTail(-a) + UpperTail(b)));
}

ActionCells::ActionCells(double width) {
  if (!(width > 0.0 && width <= kMaxWidth)) {
    std::ostringstream msg;
    msg << "action cell width must be in (0, " << kMaxWidth << "], got " << width;
    throw std::invalid_argument(msg.str());
  }
  // The small slack keeps 2 / 0.1 at 20 cells despite its rounding.
  const int n = static_cast<int>(std::ceil(2.0 / width - 1e-9));
  pre_tanh_edges_.resize(static_cast<size_t>(n) + 1);
  pre_tanh_edges_.front() = -kInf;
  pre_tanh_edges_.back() = kInf;
  for (int j = 1; j < n; ++j) pre_tanh_edges_[static_cast<size_t>(j)] = std::atanh(-1.0 + 2.0 * j / n);
}

void ActionCells::SquashedGaussianLogProbs(double mu, double log_std, double* log_prob) const {
  const double inv_sigma = std::exp(-log_std);
  double lo = -kInf;
  for (int j = 0; j < count(); ++j) {
    const double e = pre_tanh_edges_[static_cast<size_t>(j) + 1];
    const double hi = e == kInf ? kInf : (e - mu) * inv_sigma;
    log_prob[j] = LogNormalInterval(lo, hi);
    lo = hi;
  }
}

void ActionCells::UniformLogProbs(double* log_prob) const {
  std::fill(log_prob, log_prob + count(), -std::log(static_cast<double>(count())));
}

void CellShiftRows(const MatrixRef& mean_pi, const MatrixRef& log_std_pi, const MatrixRef& mean_c,
                   const MatrixRef& log_std_c, const Eigen::Ref<const Eigen::VectorXi>& uniform,
                   const ActionCells& cells, int samples, std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> kl,
                   Eigen::Ref<Eigen::VectorXd> tv, Eigen::Ref<Eigen::VectorXd> std_error,
                   Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) {
  CheckSameShape(mean_pi, "mean_pi", log_std_pi, "log_std_pi");
  CheckSameShape(mean_pi, "mean_pi", mean_c, "mean_d");
  CheckSameShape(mean_pi, "mean_pi", log_std_c, "log_std_d");
  const Eigen::Index rows = mean_pi.rows(), dims = mean_pi.cols();
  CheckOutput(uniform.size(), rows, "uniform");
  CheckOutput(kl.size(), rows, "kl");
  CheckOutput(lower.size(), rows, "lower");
  CheckOutput(upper.size(), rows, "upper");
  CheckMonteCarloOutputs(rows, tv.size(), std_error.size(), samples);
  const int n = cells.count();
  // Per dimension (columns): the collector's (c) and pi_phi's (p) log cell
  // probabilities and their running sums for drawing cells; sized once.
  Eigen::MatrixXd log_c(n, dims), log_p(n, dims), cum_c(n, dims), cum_p(n, dims);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Eigen::Index i = 0; i < rows; ++i) {
    double kl_cp = 0.0, kl_pc = 0.0, keep = 1.0, max_tv = 0.0;
    for (Eigen::Index d = 0; d < dims; ++d) {
      if (uniform(i) != 0) {
        cells.UniformLogProbs(log_c.col(d).data());
      } else {
        cells.SquashedGaussianLogProbs(mean_c(i, d), log_std_c(i, d), log_c.col(d).data());
      }
      cells.SquashedGaussianLogProbs(mean_pi(i, d), log_std_pi(i, d), log_p.col(d).data());
      double sum_c = 0.0, sum_p = 0.0, tv_d = 0.0;
      for (int j = 0; j < n; ++j) {
        const double pc = std::exp(log_c(j, d)), pp = std::exp(log_p(j, d));
        if (pc > 0.0) kl_cp += pc * (log_c(j, d) - log_p(j, d));
        if (pp > 0.0) kl_pc += pp * (log_p(j, d) - log_c(j, d));
        tv_d += std::fabs(pc - pp);
        cum_c(j, d) = sum_c += pc;
        cum_p(j, d) = sum_p += pp;
      }
      cum_c.col(d) /= sum_c;  // The sums are 1 up to rounding.
      cum_p.col(d) /= sum_p;
      tv_d = std::min(1.0, 0.5 * tv_d);
      keep *= 1.0 - tv_d;
      max_tv = std::max(max_tv, tv_d);
    }
    kl(i) = std::max(0.0, kl_cp);
    const double kl_min = std::max(0.0, std::min(kl_cp, kl_pc));
    lower(i) = max_tv;
    upper(i) = std::max(max_tv, std::min(1.0 - keep, TvUpperFromKl(kl_min)));
    MonteCarloMean g;
    for (int s = 0; s < samples; ++s) {
      // L = log c - log p at a cell vector drawn from each law; a pair shares its uniforms.
      double l_at_c = 0.0, l_at_p = 0.0;
      for (Eigen::Index d = 0; d < dims; ++d) {
        const double u = unit(rng);
        const double* cc = cum_c.col(d).data();
        const double* cp = cum_p.col(d).data();
        const int jc = std::min<int>(n - 1, static_cast<int>(std::upper_bound(cc, cc + n, u) - cc));
        const int jp = std::min<int>(n - 1, static_cast<int>(std::upper_bound(cp, cp + n, u) - cp));
        l_at_c += log_c(jc, d) - log_p(jc, d);
        l_at_p += log_c(jp, d) - log_p(jp, d);
      }
      g.Add(TvPairTerm(l_at_c, l_at_p));
    }
    tv(i) = g.mean();
    std_error(i) = g.std_error();
  }
}

}  // namespace m3po::estimators
