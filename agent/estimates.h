// The live estimates of the discrepancy's inputs (section 5 and Theorems 3-7:
// eps_m, eps_pi, eps_m', the slope d eps_m' / d eps_pi, eps_r, r_max and the
// per-depth errors E_j), as one record: agent/live_estimator.h measures it at
// the end of every epoch for the algorithms with a model (docs/trainer.md,
// "Estimates"), the k schedule reads it, the progress row carries it and the
// checkpoint stores it.
#pragma once

#include <limits>
#include <vector>

namespace m3po::agent {

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// One epoch's estimates; a value not measured (before the first fit, or for
// an algorithm without a model) is NaN, and the per-depth errors are empty.
struct Estimates {
  double eps_m = kNotMeasured;           // Model error on pi_D's data never fitted (Definition 1).
  double eps_m_std_error = kNotMeasured;
  double eps_m_nll = kNotMeasured;
  double eps_pi = kNotMeasured;          // TV(pi_phi, pi_D), the quantile over histories (Definition 2).
  double eps_pi_std_error = kNotMeasured;  // Of eps_pi: its 95% order-statistic interval / (2 x 1.96).
  double eps_pi_tv_mean = kNotMeasured;
  double eps_pi_tv_mean_std_error = kNotMeasured;
  double eps_pi_kl = kNotMeasured;
  double eps_pi_kl_std_error = kNotMeasured;
  double eps_m_prime = kNotMeasured;     // Model error on the current policy's fresh data (eps_m').
  double eps_m_prime_std_error = kNotMeasured;
  double eps_m_prime_nll = kNotMeasured;
  double slope = kNotMeasured;           // d eps_m' / d eps_pi over the last epochs.
  double slope_std_error = kNotMeasured;
  double eps_r = kNotMeasured;           // Mean |r - r_theta| (Theorem 7).
  double r_max = kNotMeasured;           // Largest |r| seen, with a margin (Theorem 7).
  std::vector<double> eps_m_prime_by_depth;  // E_j, j = 1.. (the depth-aware discrepancy).

  // Visits every scalar field as f(field reference), in a fixed order (the checkpoint's).
  template <typename F>
  void VisitScalars(F&& f) {
    for (double* v : {&eps_m, &eps_m_std_error, &eps_m_nll, &eps_pi, &eps_pi_tv_mean, &eps_pi_kl,
                      &eps_pi_kl_std_error, &eps_m_prime, &eps_m_prime_std_error, &eps_m_prime_nll, &slope,
                      &slope_std_error, &eps_r, &r_max, &eps_pi_std_error, &eps_pi_tv_mean_std_error})
      f(*v);
  }
};

}  // namespace m3po::agent
