#include "envs/half_cheetah.h"

#include <stdexcept>

namespace m3po::envs {
namespace {

MujocoEnvDefinition Definition() {
  return {"halfcheetah",
          "half_cheetah.xml",
          17,
          HalfCheetahEnv::kFrameSkip,
          "",
          {"Gymnasium's HalfCheetah-v4 (openai/gym, gym/envs/mujoco/half_cheetah_v4.py, assets/half_cheetah.xml)",
           {"the floor plane is drawn 200 x 4 m (Gym's 40 x 40; planes are infinite for collisions) and the contact "
            "buffers are sized njmax 300 / nconmax 60 (MuJoCo's 500 / 100): the same physics"}},
          "2.1.3 or later (Gym v4's mujoco bindings)"};
}

GymRewardWeights Weights() {
  GymRewardWeights w;
  w.ctrl_cost = HalfCheetahEnv::kCtrlCost;
  return w;  // No healthy reward.
}

}  // namespace

MujocoEnvSettings HalfCheetahEnv::DefaultSettings() {
  // Gym's TimeLimit of 1000 steps; one task.
  return ReferenceSettings({ResetNoise::Kind::kUniform, kResetNoise}, {ResetNoise::Kind::kGaussian, kResetNoise},
                           SwitchClock::kNever);
}

HalfCheetahEnv::HalfCheetahEnv(const MujocoEnvSettings& settings)
    : GymLocomotionEnv(Definition(), settings, Weights(), "HalfCheetah-v4") {}

bool HalfCheetahEnv::IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const {
  if (obs.size() != spec_.obs_dim) throw std::invalid_argument("halfcheetah IsTerminal: obs must have 17 entries");
  return false;
}

}  // namespace m3po::envs
