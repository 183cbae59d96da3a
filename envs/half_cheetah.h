// halfcheetah: Gymnasium's HalfCheetah-v4 (gym/envs/mujoco/half_cheetah_v4.py),
// single-task, for returns comparable with published learning curves. The
// model is assets/half_cheetah.xml, whose physics equals Gym's half_cheetah.xml
// (Euler, timestep 0.01 s); frame skip 5 (dt 0.05 s); 1000 steps, then
// truncated; never terminates. Reset: qpos0 + U(-0.1, 0.1), qvel 0.1 * N(0, 1).
// Observation (17): qpos[1:9], qvel[0:9] (as halfcheetah-fwd-bwd).
// Reward: vx - 0.1 |a|^2 (GymLocomotionEnv).
#pragma once

#include "envs/gym_locomotion.h"
#include "envs/half_cheetah_fwd_bwd.h"

namespace m3po::envs {

class HalfCheetahEnv final : public GymLocomotionEnv {
 public:
  static constexpr double kCtrlCost = 0.1;    // half_cheetah_v4.py: ctrl_cost_weight.
  static constexpr double kResetNoise = 0.1;  // reset_noise_scale.
  static constexpr int kFrameSkip = 5;
  static MujocoEnvSettings DefaultSettings();
  explicit HalfCheetahEnv(const MujocoEnvSettings& settings = DefaultSettings());

  bool IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const override;

 private:
  void Observe(Eigen::Ref<Eigen::VectorXd> obs) const override { CheetahObservation(*data_, 0, obs); }
};

}  // namespace m3po::envs
