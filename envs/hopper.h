// hopper: Gymnasium's Hopper-v4 (gym/envs/mujoco/hopper_v4.py), for returns
// comparable with published learning curves. Model assets/hopper.xml (Gym's
// hopper.xml: RK4, timestep 0.002 s); frame skip 4 (dt 0.008 s); 1000 steps,
// then truncated. Reset: qpos0 + U(-5e-3, 5e-3), qvel U(-5e-3, 5e-3).
// Observation (11): qpos[1:6] (height z, torso angle, thigh, leg, foot angles),
// then clip(qvel, -10, 10).
// Reward: vx + 1 (healthy) - 1e-3 |a|^2 (GymLocomotionEnv).
// Termination (Gym's is_healthy, every comparison strict): the episode ends
// unless every entry of qpos[2:] and of the unclipped qvel is in (-100, 100),
// 0.7 < z < inf and -0.2 < angle < 0.2. IsTerminal(obs) is the same rule on the
// observation (MBPO's static Hopper termination function): it sees the
// velocities clipped to +-10, so only the env's own rule catches |qvel| >= 100.
#pragma once

#include <limits>

#include "envs/gym_locomotion.h"

namespace m3po::envs {

class HopperEnv final : public GymLocomotionEnv {
 public:
  // hopper_v4.py's constructor defaults.
  static constexpr double kCtrlCost = 1e-3;        // ctrl_cost_weight.
  static constexpr double kHealthyReward = 1.0;    // healthy_reward.
  static constexpr double kResetNoise = 5e-3;      // reset_noise_scale (qpos and qvel uniform).
  static constexpr double kStateBound = 100.0;     // healthy_state_range (-100, 100).
  static constexpr double kMinZ = 0.7;             // healthy_z_range (0.7, inf).
  static constexpr double kMaxZ = std::numeric_limits<double>::infinity();
  static constexpr double kMaxAngle = 0.2;         // healthy_angle_range (-0.2, 0.2).
  static constexpr double kVelocityClip = 10.0;    // _get_obs: clip(qvel, -10, 10).
  static constexpr int kFrameSkip = 4;
  static MujocoEnvSettings DefaultSettings();
  explicit HopperEnv(const MujocoEnvSettings& settings = DefaultSettings());

  bool IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const override;

 private:
  void Observe(Eigen::Ref<Eigen::VectorXd> obs) const override;
  // Gym's rule on qpos and the unclipped qvel (the observation clips them).
  bool IsTerminalState(const Eigen::VectorXd& obs) const override;
};

}  // namespace m3po::envs
