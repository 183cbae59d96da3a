#include "envs/humanoid_direc.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace m3po::envs {
namespace {

MujocoEnvDefinition Definition() {
  return {"humanoid-direc",
          "humanoid.xml",
          45,
          HumanoidDirecEnv::kFrameSkip,
          kDirectionTask,
          {"PEARL's humanoid-dir (katerakelly/oyster, rlkit/envs/humanoid_dir.py: HumanoidDirEnv) on Gym's "
           "humanoid.xml with frame skip 5; two directions switched within the episode as in the paper (A.11)",
           {"two directions, +x and -x (the paper: 'two different directions'); PEARL draws the direction's angle "
            "uniformly in [0, 2 pi)",
            "a switch always flips the direction (the paper's 'randomly selected' could repeat one)",
            "observation: qpos[2:] and qvel (45, MBPO's truncated humanoid); PEARL's is Gym's 376 (adding cinert, "
            "cvel, qfrc_actuator and cfrc_ext)",
            "the centre of mass from the positions after the step; Gym's mass_center reads the xipos that mj_step "
            "leaves at its last substep's start (the same velocity, one physics step earlier)",
            "cfrc_ext from mj_rnePostConstraint after the step (MuJoCo 1.50 filled it inside mj_step)"}},
          "1.50 (PEARL's mujoco-py 1.50.1.63)"};
}

}  // namespace

MujocoEnvSettings HumanoidDirecEnv::DefaultSettings() {
  return ReferenceSettings({ResetNoise::Kind::kUniform, kResetNoise}, {ResetNoise::Kind::kUniform, kResetNoise});
}

HumanoidDirecEnv::HumanoidDirecEnv(const MujocoEnvSettings& settings) : MujocoEnv(Definition(), settings) {
  TrackSubtreeCom("world");  // Gym's mass_center: sum(body_mass * xipos) / sum(body_mass).
  ComputeExternalForces();
}

bool HumanoidDirecEnv::IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const {
  if (obs.size() != spec_.obs_dim) throw std::invalid_argument("humanoid IsTerminal: obs must have 45 entries");
  if (!obs.allFinite()) return true;
  return obs[0] < kMinZ || obs[0] > kMaxZ;  // PEARL: done = qpos[2] < 1.0 or qpos[2] > 2.0.
}

void HumanoidDirecEnv::Observe(Eigen::Ref<Eigen::VectorXd> obs) const {
  obs.head(model_->nq - 2) = Eigen::Map<const Eigen::VectorXd>(data_->qpos + 2, model_->nq - 2);
  obs.tail(model_->nv) = Eigen::Map<const Eigen::VectorXd>(data_->qvel, model_->nv);
}

void HumanoidDirecEnv::Reward(const Eigen::Vector2d& velocity, const Eigen::VectorXd& ctrl, StepResult& out) {
  const double impact = std::min(
      kImpactCost * SquaredExternalForces(*model_, *data_, std::numeric_limits<double>::infinity()), kMaxImpactCost);
  out.task_reward = kVelocityWeight * task_.Direction() * velocity.x();
  out.reward = out.task_reward - kCtrlCost * ctrl.squaredNorm() - impact + kAliveBonus;
}

}  // namespace m3po::envs
