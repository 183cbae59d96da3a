// ant-fwd-bwd = PEARL's ant-dir with forward_backward. The reward and the
// termination rule below are PEARL's ant_dir.py, written here by hand.
#include "envs/ant_fwd_bwd.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::SeedWhere;

double PushedTaskReward(AntFwdBwdEnv& env, double push) {
  env.MutableData().qvel[0] = push;
  double sum = 0.0;
  for (int t = 0; t < 5; ++t) sum += env.Step(Eigen::VectorXd::Zero(8)).task_reward;
  return sum;
}

TEST(AntFwdBwd, PushForwardRewardsForwardTaskOnly) {
  AntFwdBwdEnv env;
  env.Reset(SeedWhere(env, [](auto& e) { return e.Direction() > 0; }));
  EXPECT_GT(PushedTaskReward(env, 2.0), 0.0);
  env.Reset(SeedWhere(env, [](auto& e) { return e.Direction() < 0; }));
  EXPECT_LT(PushedTaskReward(env, 2.0), 0.0);
}

// PEARL: d * vx - 0.5 |a|^2 - 0.5e-3 * sum(clip(cfrc_ext, -1, 1)^2) + 1, vx the
// torso's x displacement / dt, with the external forces of the state mj_step left.
TEST(AntFwdBwd, RewardIsPearlsAntDir) {
  AntFwdBwdEnv env;
  env.Reset(2);
  for (int t = 0; t < 40; ++t) env.Step(Eigen::VectorXd::Zero(8));  // Land on the ground.
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(8, 0.5);      // |a|^2 = 2 by hand.
  double contacts = 0.0;
  for (int t = 0; t < 20; ++t) {
    const double x0 = env.Data().qpos[0];
    const StepResult& r = env.Step(a);
    const double vx = (env.Data().qpos[0] - x0) / 0.05;
    double contact = 0.0;
    for (int i = 0; i < 6 * env.Model().nbody; ++i) contact += std::pow(std::clamp(env.Data().cfrc_ext[i], -1.0, 1.0), 2);
    contacts += contact;
    EXPECT_NEAR(r.task_reward, env.Direction() * vx, 1e-12);
    EXPECT_NEAR(r.reward, env.Direction() * vx - 0.5 * 2.0 - 0.5e-3 * contact + 1.0, 1e-12);
  }
  EXPECT_GT(contacts, 0.0);  // On the ground, mj_rnePostConstraint filled cfrc_ext.
}

TEST(AntFwdBwd, ResetIsPearlsFromQpos0) {
  AntFwdBwdEnv env;
  const testing::NoiseExtent e = testing::ResetNoiseExtent(env, 30, testing::Qpos0(env.Model()));
  // PEARL's ant.py: qpos0 + U(-0.1, 0.1), qvel 0.1 N(0, 1) (which exceeds 0.1 in 30 x 14 draws).
  EXPECT_LE(e.max_qpos, 0.1);
  EXPECT_GT(e.max_qpos, 0.09);
  EXPECT_GT(e.max_qvel, 0.1);
  EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(env.Data().qpos + 3).norm(), 1.0, 1e-12);  // Renormalised.
}


TEST(AntFwdBwd, TerminationRuleIsPearls) {
  AntFwdBwdEnv env;
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(27);
  obs[0] = 0.5;
  EXPECT_FALSE(env.IsTerminal(obs));
  // Bounds are inclusive (PEARL: 0.2 <= z <= 1.0); any non-finite entry ends it.
  testing::ExpectTerminal(env, obs, {{0, 0.2, false}, {0, 1.0, false}, {0, 0.19, true}, {0, 1.01, true},
                                     {20, std::nan(""), true}});
  EXPECT_THROW(env.IsTerminal(Eigen::VectorXd::Zero(26)), std::invalid_argument);
  // Thrown upwards, the torso leaves [0.2, 1.0] within a second.
  env.Reset(3);
  env.MutableData().qvel[2] = 8.0;
  bool terminated = false;
  for (int t = 0; t < 20 && !terminated; ++t) terminated = env.Step(Eigen::VectorXd::Zero(8)).terminated;
  EXPECT_TRUE(terminated);
}

// dt 0.05 s: 10-20 s of simulated time are U{200..400} steps.
TEST(AntFwdBwd, DirectionFlipsAroundEveryFifteenSeconds) {
  AntFwdBwdEnv env;
  EXPECT_NE(env.Spec().task_process.find("U{200..400} steps (10-20 s"), std::string::npos);
  const std::vector<int> gaps = testing::SwitchGaps(env, 1, 1000);
  EXPECT_GE(gaps.size(), 2u);  // The unactuated ant stands for the 1000 steps: 2-5 switches.
  for (int gap : gaps) {
    EXPECT_GE(gap, 200);
    EXPECT_LE(gap, 400);
  }
}

}  // namespace
}  // namespace m3po::envs
