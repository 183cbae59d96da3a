// d eps_m' / d eps_pi (Assumption 5): the local slope of the model error
// against the policy shift, fitted by least squares across data from policies
// of different ages (Figure 10). Each point i is one policy: x_i its eps_pi
// against pi_D, y_i the model's eps_m' on fresh data from it.
#pragma once

#include <Eigen/Core>

#include "estimators/summary.h"

namespace m3po::estimators {

struct SlopeFit {
  long n = 0;
  double slope = Summary::kNan;             // d eps_m' / d eps_pi
  double slope_std_error = Summary::kNan;
  double intercept = Summary::kNan;         // eps_m' at eps_pi = 0 (Assumption 5: ~ eps_m)
  double intercept_std_error = Summary::kNan;
  double residual_std = Summary::kNan;      // sqrt(RSS / (n - 2)); OLS only
  double r_squared = Summary::kNan;
};

// Ordinary least squares y = intercept + slope x. The standard errors are the
// classical ones, sigma_hat^2 / Sxx and sigma_hat^2 (1/n + xbar^2 / Sxx), valid
// for independent homoscedastic residuals. Throws std::invalid_argument unless
// n >= 3, sizes match, values are finite and x is not constant.
SlopeFit FitSlope(const Eigen::Ref<const Eigen::VectorXd>& eps_pi,
                  const Eigen::Ref<const Eigen::VectorXd>& eps_m_prime);

// Weighted least squares with known per-point standard errors of y (e.g. each
// eps_m' estimate's tv.std_error): weights 1 / y_std_error^2 and standard
// errors from the known variances (1 / sum w (x - xbar_w)^2). Needs n >= 2,
// all y_std_error > 0. residual_std is left nan; r_squared is the weighted one.
SlopeFit FitSlopeWeighted(const Eigen::Ref<const Eigen::VectorXd>& eps_pi,
                          const Eigen::Ref<const Eigen::VectorXd>& eps_m_prime,
                          const Eigen::Ref<const Eigen::VectorXd>& eps_m_prime_std_error);

struct SlopeWindowSettings {
  // Most recent points kept (older policies drop out: the slope is local,
  // Assumption 5), >= 3.
  int capacity = 20;
  // Weighted fit (FitSlopeWeighted) when every kept point has a std_error > 0;
  // otherwise ordinary least squares.
  bool weighted = false;
  // The fit is nan unless eps_pi's spread over the kept points (max - min)
  // exceeds this many of its standard errors (their root mean square, from
  // the points that carry one): below that, the x of the regression is
  // noise, and so is its slope. >= 0; points without an eps_pi standard
  // error are not held to it.
  double min_spread_std_errors = 3.0;

  // Throws std::invalid_argument naming the parameter and its range.
  void Validate() const;
};

// The points of the slope fit as they arrive, one per evaluated policy age,
// in a ring buffer allocated once. Reset() forgets them, Add() appends (nan
// points are skipped; a nan eps_pi_std_error means none is known), Fit() fits
// the kept points.
class SlopeWindow {
 public:
  explicit SlopeWindow(const SlopeWindowSettings& settings = {});
  void Reset();
  void Add(double eps_pi, double eps_m_prime, double eps_m_prime_std_error = Summary::kNan,
           double eps_pi_std_error = Summary::kNan);
  long size() const { return size_; }
  // The fit of the kept points; a SlopeFit with n set and nan fields when it
  // is not identifiable yet (fewer than 3 points, or eps_pi constant), so the
  // trainer can log nan instead of catching; nan too when eps_pi's spread
  // is within min_spread_std_errors of its standard errors.
  SlopeFit Fit() const;

 private:
  SlopeWindowSettings settings_;
  Eigen::VectorXd x_, y_, se_, x_se_;
  long size_ = 0, next_ = 0;
};

}  // namespace m3po::estimators
