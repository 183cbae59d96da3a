#include "agent/policy/mppi.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace m3po::agent {

void MppiSettings::Validate() const {
  const auto require = [](bool ok, const char* name, const char* range) {
    if (!ok) throw std::invalid_argument(std::string("l2a-mppi-") + name + " must be " + range);
  };
  require(samples >= 1, "samples", ">= 1");
  require(horizon >= 1, "horizon", ">= 1");
  require(temperature > 0 && std::isfinite(temperature), "temperature", "> 0");
  require(noise >= 0 && std::isfinite(noise), "noise", ">= 0");
  require(discount > 0 && discount <= 1, "discount", "in (0, 1]");
}

Mppi::Mppi(const MppiSettings& settings, const Eigen::VectorXd& low, const Eigen::VectorXd& high, int obs_dim)
    : settings_((settings.Validate(), settings)) {
  if (low.size() != high.size() || low.size() < 1 || (low.array() > high.array()).any())
    throw std::invalid_argument("Mppi: action bounds must have the same size >= 1 and low <= high");
  low_ = low.cast<float>().transpose();
  high_ = high.cast<float>().transpose();
  sigma_ = (static_cast<float>(settings_.noise) * 0.5f) * (high_ - low_);
  const int n = settings_.samples, a = static_cast<int>(low.size());
  sequences_.setZero(n, settings_.horizon * a);
  obs_.setZero(n, obs_dim);
  next_obs_.setZero(n, obs_dim);
  step_actions_.setZero(n, a);
  rewards_.setZero(n);
  returns_.setZero(n);
  weights_.setZero(n);
}

void Mppi::ResetNominal(Eigen::MatrixXf* nominal) const {
  nominal->resize(settings_.horizon, low_.size());
  nominal->rowwise() = 0.5f * (low_ + high_);
}

void Mppi::Plan(const Eigen::Ref<const Eigen::VectorXf>& obs, const Dynamics& model, Eigen::MatrixXf* nominal,
                std::mt19937_64& rng, Eigen::VectorXf* action) {
  const int n = settings_.samples, h = settings_.horizon, a = static_cast<int>(low_.size());
  if (nominal->rows() != h || nominal->cols() != a) throw std::invalid_argument("Mppi::Plan: nominal must be H x act_dim");
  std::normal_distribution<float> normal;
  // Sequences: nominal + noise, clipped to the bounds; row 0 is the nominal itself.
  for (int t = 0; t < h; ++t) {
    auto block = sequences_.middleCols(t * a, a);
    for (int d = 0; d < a; ++d) {
      for (int i = 0; i < n; ++i) {
        const float u = (*nominal)(t, d) + (i == 0 ? 0.0f : sigma_(d) * normal(rng));
        block(i, d) = std::min(std::max(u, low_(d)), high_(d));
      }
    }
  }
  // Rollouts: all N sequences as one batch per step.
  obs_.rowwise() = obs.transpose();
  returns_.setZero();
  float discount = 1.0f;
  for (int t = 0; t < h; ++t) {
    step_actions_ = sequences_.middleCols(t * a, a);
    model(obs_, step_actions_, &next_obs_, &rewards_);
    returns_ += discount * rewards_;
    discount *= static_cast<float>(settings_.discount);
    obs_.swap(next_obs_);
  }
  // Weights exp((R_i - max R) / (lambda sigma_R)), normalised; a diverged rollout weighs nothing.
  returns_ = returns_.unaryExpr([](float r) { return std::isfinite(r) ? r : -3.0e38f; });
  const float best = returns_.maxCoeff();
  const float mean = returns_.mean();
  const float spread = std::sqrt((returns_.array() - mean).square().mean());
  const float scale = static_cast<float>(settings_.temperature) * spread;
  if (!(scale > 0.0f) || !std::isfinite(scale)) {
    weights_ = (returns_.array() == best).cast<float>().matrix();  // All equal (or degenerate): the best ones.
  } else {
    weights_ = ((returns_.array() - best) / scale).exp().matrix();
  }
  weights_ /= weights_.sum();
  // New plan, executed step, shift.
  for (int t = 0; t < h; ++t) nominal->row(t).noalias() = weights_.transpose() * sequences_.middleCols(t * a, a);
  *action = nominal->row(0).transpose();
  for (int t = 0; t + 1 < h; ++t) nominal->row(t) = nominal->row(t + 1);
}

}  // namespace m3po::agent
