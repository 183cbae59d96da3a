#include "envs/half_cheetah_fwd_bwd.h"

#include <gtest/gtest.h>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::SeedWhere;

// A scripted forward push (root x velocity +3 m/s, no control) for 5 steps.
double PushedTaskReward(HalfCheetahFwdBwdEnv& env, double push) {
  env.MutableData().qvel[0] = push;
  double sum = 0.0;
  for (int t = 0; t < 5; ++t) sum += env.Step(Eigen::VectorXd::Zero(6)).task_reward;
  return sum;
}

TEST(HalfCheetahFwdBwd, PushForwardRewardsForwardTaskOnly) {
  HalfCheetahFwdBwdEnv env;
  env.Reset(SeedWhere(env, [](auto& e) { return e.Direction() > 0; }));
  const double fwd = PushedTaskReward(env, 3.0);
  env.Reset(SeedWhere(env, [](auto& e) { return e.Direction() < 0; }));
  const double bwd = PushedTaskReward(env, 3.0);
  EXPECT_GT(fwd, 0.0);
  EXPECT_LT(bwd, 0.0);
  env.Reset(SeedWhere(env, [](auto& e) { return e.Direction() < 0; }));
  EXPECT_GT(PushedTaskReward(env, -3.0), 0.0);  // Pushed backward under the backward task.
}

TEST(HalfCheetahFwdBwd, RewardIsDirectionTimesVelocityMinusControlCost) {
  HalfCheetahFwdBwdEnv env;
  env.Reset(3);
  Eigen::VectorXd a(6);
  a << 0.5, -0.2, 1.0, 0.0, -1.0, 0.3;
  const double x0 = env.Data().qpos[0];
  const double d = env.Direction();
  const StepResult& r = env.Step(a);
  const double vx = (env.Data().qpos[0] - x0) / 0.05;
  // Independent arithmetic of the same formula: |a|^2 = 0.25+0.04+1+0+1+0.09 = 2.38.
  EXPECT_NEAR(r.reward, d * vx - 0.05 * 2.38, 1e-12);
  EXPECT_EQ(r.task_reward, d * vx);
}

TEST(HalfCheetahFwdBwd, ObservationIsQposWithoutXThenQvel) {
  HalfCheetahFwdBwdEnv env;
  env.Reset(1);
  const StepResult& r = env.Step(Eigen::VectorXd::Constant(6, 0.3));
  ASSERT_EQ(r.obs.size(), 17);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(r.obs[i], env.Data().qpos[i + 1]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(r.obs[8 + i], env.Data().qvel[i]);
  // Gym's half-cheetah (its constants: half_cheetah_test) at PEARL's frame skip.
  testing::ExpectSimulation(env, mjINT_EULER, 0.01, 5, 0.05, 1000);
}

// dt 0.05 s: 10-20 s of simulated time are U{200..400} steps.
TEST(HalfCheetahFwdBwd, DirectionFlipsOnSchedule) {
  HalfCheetahFwdBwdEnv env;
  EXPECT_NE(env.Spec().task_process.find("U{200..400} steps (10-20 s"), std::string::npos);
  int n = 0;
  for (uint64_t seed = 0; seed < 2; ++seed) {
    env.Reset(seed);
    double d = env.Direction();
    int last = 0;
    for (int t = 1; t <= 1000; ++t) {
      const StepResult& r = env.Step(Eigen::VectorXd::Zero(6));
      if (r.task.switched) {
        EXPECT_EQ(env.Direction(), -d);
        EXPECT_GE(t - last, 200);
        EXPECT_LE(t - last, 400);
        d = env.Direction();
        last = t;
        ++n;
      }
      EXPECT_EQ(r.task.description, d > 0 ? "forward" : "backward");
      EXPECT_EQ(r.truncated, t == 1000);
    }
  }
  // 1000 steps hold 2-4 switches at gaps in [200, 400].
  EXPECT_GE(n, 4);
  EXPECT_LE(n, 8);
}

TEST(HalfCheetahFwdBwd, NeverTerminates) {
  HalfCheetahFwdBwdEnv env;
  EXPECT_FALSE(env.IsTerminal(Eigen::VectorXd::Constant(17, -100.0)));
}

}  // namespace
}  // namespace m3po::envs
