// Pieces shared by the two ant environments (ant-fwd-bwd, ant-crippled-leg),
// both on assets/ant.xml (Gym's ant) with frame skip 5 (dt 0.05 s).
// Observation (27, PEARL's and MBPO's): qpos[2:15] (torso z, orientation
// quaternion, 8 joint angles), qvel[0:14]; no contact forces.
#pragma once

#include <Eigen/Core>
#include <string>

#include "envs/mujoco_env.h"

namespace m3po::envs::ant {

inline constexpr int kObsDim = 27;
inline constexpr int kFrameSkip = 5;  // PEARL's AntEnv and Gym's Ant.

void Observation(const mjModel& m, const mjData& d, Eigen::Ref<Eigen::VectorXd> obs);
// An ant env's definition: assets/ant.xml, 27 observations, frame skip 5; task and reference to fill.
MujocoEnvDefinition Definition(const std::string& name);

}  // namespace m3po::envs::ant
