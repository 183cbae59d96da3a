// eps_pi (Definition 2): the shift between the current meta-policy pi_phi and
// the data-collection policy pi_D, from both policies' Gaussian heads
// evaluated on the same N sampled histories.
#pragma once

#include <random>

#include "estimators/gaussian.h"
#include "estimators/summary.h"

namespace m3po::estimators {

struct PolicyShiftSettings {
  // Quantile over histories reported next to the mean; Definition 2 takes the
  // max over histories, and a high quantile is its stable surrogate. In (0, 1).
  double quantile = 0.95;
  // Monte Carlo draws per history for the TV estimate, >= 2. Per-history
  // standard error <= 0.5 / sqrt(mc_samples) (0.044 at 128).
  int mc_samples = 128;
  // Resolution s of the TV, in pre-tanh action units: both policies' actions
  // seen through N(0, s^2) jitter added before tanh (a post-processing, so by
  // data processing never above the unsmoothed TV). 0: Definition 2 as printed.
  // A Gaussian head N(mu, sigma^2) becomes N(mu, sigma^2 + s^2) exactly; the
  // uniform policy becomes UniformPreTanhLaw(s). In [0, UniformPreTanhLaw::kMaxResolution].
  double resolution = 0.0;
  // Width of the action cells (estimators/action_cells.h), in action units: both
  // policies seen through the cell their action falls in, ceil(2 / width) equal
  // cells per dimension on [-1, 1] (again a post-processing: never above the
  // unsmoothed TV). 0: off. In [0, ActionCells::kMaxWidth]; at most one of
  // resolution and action_cell is non-zero.
  double action_cell = 0.0;

  // Throws std::invalid_argument naming the parameter and its range.
  void Validate() const;
};

struct PolicyShiftEstimate {
  // KL(pi_D || pi_phi) per history, nats (the paper's measure, Figure 12).
  Summary kl;
  // Monte Carlo TV per history (Definition 2's distance), in [0, 1]. Its
  // std_error covers both the history sampling and the Monte Carlo noise;
  // the quantile carries the per-history MC noise too (an upward bias of at
  // most about mc_max_std_error at high quantiles).
  Summary tv;
  // Closed-form bounds per history (TvBoundsRows): tv_lower.x <= true x <= tv_upper.x
  // holds row by row, hence for the mean, quantile and max of the true TVs.
  Summary tv_lower;
  Summary tv_upper;
  double mc_max_std_error = Summary::kNan;  // largest per-history MC standard error
};

// Shapes: all four (histories x action_dims), the pre-tanh means and log-stds
// of pi_phi (mean_pi, log_std_pi) and of pi_D (mean_d, log_std_d) on the same
// histories. For the bounds feed tv.quantile (or tv_upper.quantile for a
// guaranteed-conservative value given the sampled histories).
PolicyShiftEstimate EstimatePolicyShift(const MatrixRef& mean_pi, const MatrixRef& log_std_pi,
                                        const MatrixRef& mean_d, const MatrixRef& log_std_d,
                                        const PolicyShiftSettings& settings, std::mt19937_64& rng);

// The same against the policies that collected each row (sampled D_env steps):
// row i's collector is the uniform random policy (estimators/uniform_policy.h)
// where uniform(i) is non-zero, else the Gaussian (mean_c, log_std_c) row i;
// rows of mean_c and log_std_c with uniform(i) set are not read. On uniform rows
// kl is KlUniformRows, tv is TvUniformMonteCarloRows, tv_lower is the trivial 0
// and tv_upper the Pinsker / Bretagnolle-Huber bound on that kl. With a
// resolution s > 0 every quantity is that of the jittered laws; with an
// action_cell width, that of the cell laws, from CellShiftRows on every row. With no
// uniform row it is EstimatePolicyShift (the same draws from rng). Why the mean
// bounds the shift to D_env's mixture from above: docs/estimators.md.
PolicyShiftEstimate EstimatePolicyShiftToCollectors(const MatrixRef& mean_pi, const MatrixRef& log_std_pi,
                                                    const MatrixRef& mean_c, const MatrixRef& log_std_c,
                                                    const Eigen::Ref<const Eigen::VectorXi>& uniform,
                                                    const PolicyShiftSettings& settings, std::mt19937_64& rng);

}  // namespace m3po::estimators
