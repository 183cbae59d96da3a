// Env::RestoreState on saved environment states (the bytes a checkpoint
// carries): any bytes must restore or throw std::invalid_argument, never crash.
// The first byte picks the environment: point-mass (pure C++) or halfcheetah
// (MuJoCo: qpos, qvel, warm start and the task process).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "envs/registry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::unique_ptr<m3po::envs::Env> envs[] = {m3po::envs::MakeEnv("point-mass"),
                                                           m3po::envs::MakeEnv("halfcheetah")};
  m3po::envs::Env& env = *envs[data[0] % 2];
  const std::vector<std::uint8_t> state(data + 1, data + size);
  try {
    env.RestoreState(state);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  // A restored state must save again and step: a sane state, a reported
  // blow-up, or (std::logic_error) the documented refusal to step an ended episode.
  env.SaveState();
  try {
    env.Step(Eigen::VectorXd::Zero(env.Spec().act_dim));
  } catch (const std::logic_error&) {
  }
  return 0;
}
