// Model predictive path integral control (Williams et al. 2015, "Model
// Predictive Path Integral Control using Covariance Variable Importance
// Sampling"), the planner of L2A as the M3PO paper ran it (A.10). At every
// step: perturb the nominal action
// sequence with N Gaussian sequences over a horizon of H steps, roll each out
// through a batched model from the current observation, and replace the
// nominal by the exponentially return-weighted average of the sequences,
//   u_t <- sum_i w_i u_{i,t},  w_i proportional to exp((R_i - max_j R_j) / (lambda sigma_R)),
// where R_i = sum_t gamma^t r_{i,t} and sigma_R is the standard deviation of
// the N returns (the temperature is relative to their spread, so one lambda
// fits every environment's reward scale). The first action is executed and
// the plan shifted by one step (warm start); sample 0 is the unperturbed
// nominal, so a good plan is never lost to the noise.
#pragma once

#include <functional>
#include <random>

#include <Eigen/Core>

namespace m3po::agent {

struct MppiSettings {
  int samples = 500;         // N sampled sequences (the speed target's; L2A's random shooting: 1000).
  int horizon = 15;          // H (the speed target's; L2A: 10).
  double temperature = 0.1;  // lambda, in units of the standard deviation of the sampled returns.
  double noise = 0.5;        // Perturbation standard deviation, as a share of half the action range.
  double discount = 1.0;     // gamma of the planned return (the repository's 1).

  // Throws std::invalid_argument naming the parameter and its range.
  void Validate() const;
};

class Mppi {
 public:
  // (obs (N x obs_dim), actions (N x act_dim)) -> next_obs (N x obs_dim), rewards (N).
  using Dynamics = std::function<void(const Eigen::MatrixXf& obs, const Eigen::MatrixXf& actions,
                                      Eigen::MatrixXf* next_obs, Eigen::VectorXf* rewards)>;

  // low, high: the action bounds (act_dim each); buffers are sized here.
  Mppi(const MppiSettings& settings, const Eigen::VectorXd& low, const Eigen::VectorXd& high, int obs_dim);

  // nominal: (H x act_dim), the previous plan (ResetNominal at an episode's
  // start); replaced by the new plan shifted one step, its last step
  // repeated. *action (act_dim) is the new plan's first action. Draws only
  // from rng; does not allocate.
  void Plan(const Eigen::Ref<const Eigen::VectorXf>& obs, const Dynamics& model, Eigen::MatrixXf* nominal,
            std::mt19937_64& rng, Eigen::VectorXf* action);
  // The plan that knows nothing: the middle of the action bounds at every step.
  void ResetNominal(Eigen::MatrixXf* nominal) const;

  const MppiSettings& settings() const { return settings_; }

 private:
  MppiSettings settings_;
  Eigen::RowVectorXf low_, high_, sigma_;
  // Scratch: sequences (N x H * act_dim, step t in columns [t * act_dim, (t + 1) * act_dim)).
  Eigen::MatrixXf sequences_, obs_, next_obs_, step_actions_;
  Eigen::VectorXf rewards_, returns_, weights_;
};

}  // namespace m3po::agent
