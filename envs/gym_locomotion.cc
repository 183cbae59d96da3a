#include "envs/gym_locomotion.h"

#include <stdexcept>
#include <utility>

namespace m3po::envs {
namespace {

// Checked before the model loads: a redraw must change the task, and there is only one.
const MujocoEnvSettings& SingleTask(const MujocoEnvSettings& s, const std::string& gym_id) {
  if (s.switch_clock != SwitchClock::kNever) {
    throw std::invalid_argument(gym_id + " has a single task: MujocoEnvSettings.switch_clock must be kNever");
  }
  return s;
}

MujocoEnvDefinition WithTask(MujocoEnvDefinition d, const std::string& gym_id) {
  d.task = "none: one task, run forward (+x) as in Gymnasium's " + gym_id + ", never switched";
  return d;
}

}  // namespace

GymLocomotionEnv::GymLocomotionEnv(MujocoEnvDefinition definition, const MujocoEnvSettings& settings,
                                   const GymRewardWeights& weights, const std::string& gym_id)
    : MujocoEnv(WithTask(std::move(definition), gym_id), SingleTask(settings, gym_id)), weights_(weights) {}

void GymLocomotionEnv::DrawTask(std::mt19937_64&, bool, TaskInfo& task) {
  task.id = 0;
  task.description = "forward";
}

void GymLocomotionEnv::Reward(const Eigen::Vector2d& velocity, const Eigen::VectorXd& ctrl, StepResult& out) {
  const double vx = velocity.x();
  out.task_reward = vx;
  // Gym's order of operations: (forward + healthy) - cost.
  out.reward = (vx + weights_.healthy_reward) - weights_.ctrl_cost * ctrl.squaredNorm();
}

}  // namespace m3po::envs
