#include "envs/hopper.h"

#include <stdexcept>

namespace m3po::envs {
namespace {

constexpr int kObsDim = 11;

MujocoEnvDefinition Definition() {
  return {"hopper",
          "hopper.xml",
          kObsDim,
          HopperEnv::kFrameSkip,
          "",
          {"Gymnasium's Hopper-v4 (openai/gym, gym/envs/mujoco/hopper_v4.py, assets/hopper.xml)",
           {"a step that terminates at step 1000 is reported as terminated only (Gym's TimeLimit also flags it "
            "truncated)"}},
          "2.1.3 or later (Gym v4's mujoco bindings)"};
}

GymRewardWeights Weights() {
  GymRewardWeights w;
  w.ctrl_cost = HopperEnv::kCtrlCost;
  w.healthy_reward = HopperEnv::kHealthyReward;
  return w;
}

// Every entry strictly inside (-100, 100); false for NaN, as Gym's comparisons are.
bool WithinStateBound(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return (v.array() > -HopperEnv::kStateBound && v.array() < HopperEnv::kStateBound).all();
}

// Gym's healthy_z and healthy_angle; false for NaN.
bool UprightAndHigh(double z, double angle) {
  return z > HopperEnv::kMinZ && z < HopperEnv::kMaxZ && angle > -HopperEnv::kMaxAngle &&
         angle < HopperEnv::kMaxAngle;
}

}  // namespace

MujocoEnvSettings HopperEnv::DefaultSettings() {
  // Gym's TimeLimit of 1000 steps; one task.
  return ReferenceSettings({ResetNoise::Kind::kUniform, kResetNoise}, {ResetNoise::Kind::kUniform, kResetNoise},
                           SwitchClock::kNever);
}

HopperEnv::HopperEnv(const MujocoEnvSettings& settings)
    : GymLocomotionEnv(Definition(), settings, Weights(), "Hopper-v4") {
  if (model_->nq != 6 || model_->nv != 6) throw std::invalid_argument("hopper.xml: Observe needs nq = nv = 6");
}

void HopperEnv::Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
  obs.head<5>() = Eigen::Map<const Eigen::Matrix<double, 5, 1>>(data_->qpos + 1);
  obs.tail<6>() = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(data_->qvel).cwiseMax(-kVelocityClip).cwiseMin(
      kVelocityClip);
}

bool HopperEnv::IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const {
  if (obs.size() != kObsDim) throw std::invalid_argument("hopper IsTerminal: obs must have 11 entries");
  // obs[1:] = qpos[2:] and the clipped qvel: Gym's state_vector()[2:] as far as the observation shows it.
  return !(UprightAndHigh(obs[0], obs[1]) && WithinStateBound(obs.tail(kObsDim - 1)));
}

bool HopperEnv::IsTerminalState(const Eigen::VectorXd&) const {
  const auto qpos = Qpos();
  return !(UprightAndHigh(qpos[1], qpos[2]) && WithinStateBound(qpos.tail(model_->nq - 2)) &&
           WithinStateBound(Qvel()));
}

}  // namespace m3po::envs
