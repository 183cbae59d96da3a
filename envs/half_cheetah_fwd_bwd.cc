#include "envs/half_cheetah_fwd_bwd.h"

#include <stdexcept>

namespace m3po::envs {
namespace {

MujocoEnvDefinition Definition() {
  return {"halfcheetah-fwd-bwd",
          "half_cheetah.xml",
          17,
          HalfCheetahFwdBwdEnv::kFrameSkip,
          kDirectionTask,
          {"PEARL's cheetah-dir (katerakelly/oyster, rlkit/envs/half_cheetah_dir.py: HalfCheetahDirEnv) on Gym's "
           "half_cheetah.xml with frame skip 5; the direction switches within the episode as in the paper (A.11)",
           {"observation: Gym's 17 entries; PEARL's rlkit/envs/half_cheetah.py is not in the reference store "
            "(PEARL-derived copies append the torso position, x included)",
            "a switch always flips the direction (the paper's 'randomly selected from forward and backward' could "
            "repeat one)"}},
          "1.50 (PEARL's mujoco-py 1.50.1.63)"};
}

}  // namespace

void CheetahObservation(const mjData& d, int root, Eigen::Ref<Eigen::VectorXd> obs) {
  obs.head<8>() = Eigen::Map<const Eigen::Matrix<double, 8, 1>>(d.qpos + root + 1);
  obs.segment<9>(8) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(d.qvel + root);
}

MujocoEnvSettings HalfCheetahFwdBwdEnv::DefaultSettings() {
  return ReferenceSettings({ResetNoise::Kind::kUniform, kResetNoise}, {ResetNoise::Kind::kGaussian, kResetNoise});
}

HalfCheetahFwdBwdEnv::HalfCheetahFwdBwdEnv(const MujocoEnvSettings& settings) : MujocoEnv(Definition(), settings) {}

bool HalfCheetahFwdBwdEnv::IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const {
  if (obs.size() != spec_.obs_dim) throw std::invalid_argument("halfcheetah IsTerminal: obs must have 17 entries");
  return false;
}

void HalfCheetahFwdBwdEnv::Reward(const Eigen::Vector2d& velocity, const Eigen::VectorXd& ctrl, StepResult& out) {
  out.task_reward = task_.Direction() * velocity.x();
  out.reward = out.task_reward - kCtrlCost * ctrl.squaredNorm();
}

}  // namespace m3po::envs
