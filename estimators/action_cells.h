// eps_pi (Definition 2) with the actions seen on a grid: each action dimension's
// range [-1, 1] is cut into n equal cells and two policies are compared by the
// probabilities they give the cells. Reading an action's cell is a
// post-processing applied to both policies, so by data processing the TV of
// the cell laws never exceeds the TV of the actions, and TV stays convex (the
// collectors' mixture argument of docs/estimators.md holds as it is).
//
// Why a grid in action units rather than jitter before tanh: tanh is a
// bijection, so the TV of squashed Gaussians is that of their pre-tanh laws,
// and two policies saturated at tanh(3) = 0.995 and tanh(4) = 0.9993 count as
// nearly disjoint although they act alike; both put all their mass in the top
// cell here. Everything is exact per dimension (the cell probabilities of
// tanh(N(mu, sigma^2)) are differences of Phi at atanh of the edges; the
// uniform policy's are 1/n), so the KL of the cell laws is exact and the TV is
// a Monte Carlo estimate over the product of the dimensions' cells.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>

#include "estimators/gaussian.h"

namespace m3po::estimators {

// The cells of one action dimension: n = ceil(2 / width) equal cells on
// [-1, 1] (of width 2 / n <= width).
class ActionCells {
 public:
  // Throws std::invalid_argument unless width is in (0, kMaxWidth].
  explicit ActionCells(double width);
  static constexpr double kMaxWidth = 2.0;

  int count() const { return static_cast<int>(pre_tanh_edges_.size()) - 1; }
  // The n + 1 edges in pre-tanh units, atanh(-1 + 2j / n): -inf and +inf at the ends.
  const std::vector<double>& pre_tanh_edges() const { return pre_tanh_edges_; }

  // log P(tanh(u) in cell j), u ~ N(mu, exp(log_std)^2), j = 0..n-1, into
  // log_prob (size n). Accurate in both tails (no underflow to -inf for
  // |z| up to ~1e150).
  void SquashedGaussianLogProbs(double mu, double log_std, double* log_prob) const;
  // log(1 / n) in each cell: the uniform random policy's cell law.
  void UniformLogProbs(double* log_prob) const;

 private:
  std::vector<double> pre_tanh_edges_;
};

// log(Phi(b) - Phi(a)) for a < b (either may be infinite), stable in both tails.
double LogNormalInterval(double a, double b);

// Per row, the cell laws of the collector (rows with uniform(i) != 0: the
// uniform policy; else the pre-tanh Gaussian mean_c, log_std_c) and of pi_phi
// (mean_pi, log_std_pi), compared:
//   kl:        KL(collector || pi_phi) of the cell laws, exact (sum over dimensions);
//   tv:        Monte Carlo TV of the joint cell laws, unbiased, with std_error
//              (the estimator of TvMonteCarloRows, the two draws of a pair sharing
//              their uniforms), `samples` >= 2 pairs per row;
//   lower:     max_d TV_d, the exact per-dimension TVs (data processing);
//   upper:     min(1 - prod_d (1 - TV_d), sqrt(KL_min / 2), sqrt(1 - exp(-KL_min))),
//              KL_min the smaller direction (product coupling; Pinsker; Bretagnolle-Huber).
// Shapes: the four matrices (rows x action dims), uniform (rows), outputs (rows).
// Consumes rows * samples * dims uniforms from rng.
void CellShiftRows(const MatrixRef& mean_pi, const MatrixRef& log_std_pi, const MatrixRef& mean_c,
                   const MatrixRef& log_std_c, const Eigen::Ref<const Eigen::VectorXi>& uniform,
                   const ActionCells& cells, int samples, std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> kl,
                   Eigen::Ref<Eigen::VectorXd> tv, Eigen::Ref<Eigen::VectorXd> std_error,
                   Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper);

}  // namespace m3po::estimators
