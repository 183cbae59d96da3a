#include "envs/ant.h"

namespace m3po::envs::ant {

MujocoEnvDefinition Definition(const std::string& name) {
  MujocoEnvDefinition d;
  d.name = name;
  d.asset = "ant.xml";
  d.obs_dim = kObsDim;
  d.frame_skip = kFrameSkip;
  return d;
}

void Observation(const mjModel& m, const mjData& d, Eigen::Ref<Eigen::VectorXd> obs) {
  obs.head(m.nq - 2) = Eigen::Map<const Eigen::VectorXd>(d.qpos + 2, m.nq - 2);
  obs.tail(m.nv) = Eigen::Map<const Eigen::VectorXd>(d.qvel, m.nv);
}

}  // namespace m3po::envs::ant
