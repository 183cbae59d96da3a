#include "agent/l2a_controller.h"

#include <stdexcept>

namespace m3po::agent {

L2aController::L2aController(const L2aSettings& settings, const WindowLayout& layout,
                             const Eigen::VectorXd& action_low, const Eigen::VectorXd& action_high,
                             std::uint64_t seed)
    : layout_(layout),
      model_(layout.obs_dim, layout.act_dim, settings.model, seed),
      mppi_(settings.mppi, action_low, action_high, layout.obs_dim) {
  if (layout.horizon != settings.model.past)
    throw std::invalid_argument("L2aController: the window length must be l2a-past (M)");
  dynamics_ = [this](const Eigen::MatrixXf& obs, const Eigen::MatrixXf& actions, Eigen::MatrixXf* next_obs,
                     Eigen::VectorXf* rewards) { model_.Predict(adapted_, obs, actions, next_obs, rewards); };
}

void L2aController::Act(const HistoryWindows& windows, int row, const Eigen::Ref<const Eigen::VectorXf>& obs,
                        Eigen::MatrixXf* nominal, std::mt19937_64& rng, Eigen::VectorXf* action) {
  const int h = layout_.horizon, len = windows.length(row);
  recent_.Resize(len, layout_.obs_dim, layout_.act_dim);
  for (int j = 0; j < len; ++j) {
    const int s = h - len + j;
    const auto slot = windows.Slot(s).row(row);
    recent_.obs.row(j) = slot.segment(layout_.obs_offset(), layout_.obs_dim);
    recent_.action.row(j) = slot.segment(layout_.act_offset(), layout_.act_dim);
    recent_.reward(j) = slot(layout_.reward_offset());
    if (s + 1 < h) {
      recent_.next_obs.row(j) = windows.Slot(s + 1).row(row).segment(layout_.obs_offset(), layout_.obs_dim);
    } else {
      recent_.next_obs.row(j) = obs.transpose();
    }
  }
  model_.Adapt(recent_, &adapted_);  // Algorithm 1 of GrBAL: theta' from the last M transitions.
  mppi_.Plan(obs, dynamics_, nominal, rng, action);
}

}  // namespace m3po::agent
