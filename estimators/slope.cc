#include "estimators/slope.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <sstream>
#include <stdexcept>

namespace m3po::estimators {
namespace {

void CheckPair(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
               long min_n) {
  if (x.size() != y.size()) {
    std::ostringstream msg;
    msg << "eps_m_prime must have one entry per eps_pi (" << x.size() << "), got " << y.size();
    throw std::invalid_argument(msg.str());
  }
  if (x.size() < min_n) {
    std::ostringstream msg;
    msg << "the slope fit needs at least " << min_n << " points (eps_pi, eps_m_prime), got "
        << x.size();
    throw std::invalid_argument(msg.str());
  }
  if (!x.allFinite()) throw std::invalid_argument("eps_pi must be finite (found nan or inf)");
  if (!y.allFinite()) throw std::invalid_argument("eps_m_prime must be finite (found nan or inf)");
}

}  // namespace

SlopeFit FitSlope(const Eigen::Ref<const Eigen::VectorXd>& eps_pi,
                  const Eigen::Ref<const Eigen::VectorXd>& eps_m_prime) {
  CheckPair(eps_pi, eps_m_prime, 3);
  const double n = static_cast<double>(eps_pi.size());
  const double xbar = eps_pi.mean(), ybar = eps_m_prime.mean();
  const Eigen::ArrayXd dx = eps_pi.array() - xbar, dy = eps_m_prime.array() - ybar;
  const double sxx = dx.square().sum(), sxy = (dx * dy).sum(), syy = dy.square().sum();
  if (!(sxx > 1e-300) || sxx <= 1e-24 * n * (xbar * xbar + 1.0)) {
    throw std::invalid_argument("eps_pi must not be constant: the slope is not identifiable");
  }
  SlopeFit fit;
  fit.n = eps_pi.size();
  fit.slope = sxy / sxx;
  fit.intercept = ybar - fit.slope * xbar;
  const double rss = std::max(0.0, syy - fit.slope * sxy);
  const double sigma2 = rss / (n - 2.0);
  fit.residual_std = std::sqrt(sigma2);
  fit.slope_std_error = std::sqrt(sigma2 / sxx);
  fit.intercept_std_error = std::sqrt(sigma2 * (1.0 / n + xbar * xbar / sxx));
  fit.r_squared = syy > 0.0 ? 1.0 - rss / syy : 1.0;
  return fit;
}

SlopeFit FitSlopeWeighted(const Eigen::Ref<const Eigen::VectorXd>& eps_pi,
                          const Eigen::Ref<const Eigen::VectorXd>& eps_m_prime,
                          const Eigen::Ref<const Eigen::VectorXd>& eps_m_prime_std_error) {
  CheckPair(eps_pi, eps_m_prime, 2);
  if (eps_m_prime_std_error.size() != eps_pi.size()) {
    std::ostringstream msg;
    msg << "eps_m_prime_std_error must have one entry per point (" << eps_pi.size() << "), got "
        << eps_m_prime_std_error.size();
    throw std::invalid_argument(msg.str());
  }
  if (!eps_m_prime_std_error.allFinite() || !(eps_m_prime_std_error.array() > 0.0).all()) {
    throw std::invalid_argument("eps_m_prime_std_error must be finite and > 0 for every point");
  }
  const Eigen::ArrayXd w = eps_m_prime_std_error.array().square().inverse();
  const double sw = w.sum();
  const double xbar = (w * eps_pi.array()).sum() / sw, ybar = (w * eps_m_prime.array()).sum() / sw;
  const Eigen::ArrayXd dx = eps_pi.array() - xbar, dy = eps_m_prime.array() - ybar;
  const double sxx = (w * dx.square()).sum(), sxy = (w * dx * dy).sum(), syy = (w * dy.square()).sum();
  if (!(sxx > 0.0) || sxx <= 1e-24 * sw * (xbar * xbar + 1.0)) {
    throw std::invalid_argument("eps_pi must not be constant: the slope is not identifiable");
  }
  SlopeFit fit;
  fit.n = eps_pi.size();
  fit.slope = sxy / sxx;
  fit.intercept = ybar - fit.slope * xbar;
  fit.slope_std_error = std::sqrt(1.0 / sxx);
  fit.intercept_std_error = std::sqrt(1.0 / sw + xbar * xbar / sxx);
  const double rss = std::max(0.0, syy - fit.slope * sxy);
  fit.r_squared = syy > 0.0 ? 1.0 - rss / syy : 1.0;
  return fit;
}

void SlopeWindowSettings::Validate() const {
  if (capacity < 3) {
    throw std::invalid_argument("capacity must be an integer >= 3, got " + std::to_string(capacity));
  }
  if (!(min_spread_std_errors >= 0.0) || !std::isfinite(min_spread_std_errors)) {
    throw std::invalid_argument("min_spread_std_errors must be finite and >= 0, got " +
                                std::to_string(min_spread_std_errors));
  }
}

SlopeWindow::SlopeWindow(const SlopeWindowSettings& settings) : settings_(settings) {
  settings_.Validate();
  x_.resize(settings_.capacity);
  y_.resize(settings_.capacity);
  se_.resize(settings_.capacity);
  x_se_.resize(settings_.capacity);
}

void SlopeWindow::Reset() { size_ = next_ = 0; }

void SlopeWindow::Add(double eps_pi, double eps_m_prime, double eps_m_prime_std_error, double eps_pi_std_error) {
  if (std::isnan(eps_pi) || std::isnan(eps_m_prime)) return;
  if (!std::isfinite(eps_pi) || !std::isfinite(eps_m_prime)) {
    throw std::invalid_argument("eps_pi and eps_m_prime must be finite or nan");
  }
  x_(next_) = eps_pi;
  y_(next_) = eps_m_prime;
  se_(next_) = eps_m_prime_std_error;
  x_se_(next_) = eps_pi_std_error;
  next_ = (next_ + 1) % settings_.capacity;
  size_ = std::min<long>(size_ + 1, settings_.capacity);
}

SlopeFit SlopeWindow::Fit() const {
  SlopeFit nan_fit;
  nan_fit.n = size_;
  const auto x = x_.head(size_), y = y_.head(size_), se = se_.head(size_);
  if (size_ < 3 || x.maxCoeff() - x.minCoeff() <= 1e-12 * (std::fabs(x.maxCoeff()) + 1e-300)) {
    return nan_fit;
  }
  double se_sq = 0.0;
  long with_se = 0;
  for (long i = 0; i < size_; ++i) {
    if (std::isfinite(x_se_(i))) {
      se_sq += x_se_(i) * x_se_(i);
      ++with_se;
    }
  }
  if (with_se > 0 &&
      !(x.maxCoeff() - x.minCoeff() > settings_.min_spread_std_errors * std::sqrt(se_sq / with_se))) {
    return nan_fit;  // eps_pi did not move beyond its noise: no slope to see.
  }
  const bool weighted = settings_.weighted && se.allFinite() && (se.array() > 0.0).all();
  try {
    return weighted ? FitSlopeWeighted(x, y, se) : FitSlope(x, y);
  } catch (const std::invalid_argument&) {
    return nan_fit;  // numerically constant eps_pi
  }
}

}  // namespace m3po::estimators
