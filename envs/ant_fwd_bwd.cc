#include "envs/ant_fwd_bwd.h"

#include <stdexcept>

namespace m3po::envs {
namespace {

MujocoEnvDefinition Definition() {
  MujocoEnvDefinition d = ant::Definition("ant-fwd-bwd");
  d.task = kDirectionTask;
  d.reference = {
      "PEARL's ant-dir with forward_backward (katerakelly/oyster, rlkit/envs/ant_dir.py: AntDirEnv; "
      "rlkit/envs/ant.py) on Gym's ant.xml; the direction switches within the episode as in the paper (A.11)",
      {"Gym's ant.xml stands in for PEARL's rlkit/envs/assets/ant.xml, which is not in the reference store",
       "a switch always flips the direction (the paper's 'same as Halfcheetah-fwd-bwd' could repeat one)",
       "cfrc_ext from mj_rnePostConstraint after the step (MuJoCo 1.50 filled it inside mj_step)"}};
  d.reference_mujoco = "1.50 (PEARL's mujoco-py 1.50.1.63)";
  return d;
}

}  // namespace

MujocoEnvSettings AntFwdBwdEnv::DefaultSettings() {
  return ReferenceSettings({ResetNoise::Kind::kUniform, kResetNoise}, {ResetNoise::Kind::kGaussian, kResetNoise});
}

AntFwdBwdEnv::AntFwdBwdEnv(const MujocoEnvSettings& settings) : MujocoEnv(Definition(), settings) {
  ComputeExternalForces();
}

bool AntFwdBwdEnv::IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const {
  if (obs.size() != ant::kObsDim) throw std::invalid_argument("ant IsTerminal: obs must have 27 entries");
  // PEARL: notdone = isfinite(state).all() and 0.2 <= z <= 1.0.
  if (!obs.allFinite()) return true;
  return !(obs[0] >= kMinZ && obs[0] <= kMaxZ);
}

void AntFwdBwdEnv::Reward(const Eigen::Vector2d& velocity, const Eigen::VectorXd& ctrl, StepResult& out) {
  out.task_reward = task_.Direction() * velocity.x();
  out.reward = out.task_reward - kCtrlCost * ctrl.squaredNorm() -
               kContactCost * SquaredExternalForces(*model_, *data_, 1.0) + kSurviveReward;
}

}  // namespace m3po::envs
