// halfcheetah = Gymnasium's HalfCheetah-v4. The reference numbers below are
// Gym's half_cheetah.xml and half_cheetah_v4.py, written here by hand; masses
// are derived from the capsule sizes, not read from the model.
#include "envs/half_cheetah.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::CapsuleVolume;
using testing::kCheetahRadius;

TEST(HalfCheetah, ModelConstantsAreGyms) {
  HalfCheetahEnv env;
  const mjModel& m = env.Model();
  // Euler: Gym's file sets no integrator, so MuJoCo's default.
  testing::ExpectSimulation(env, mjINT_EULER, 0.01, 5, 0.05, 1000);

  // settotalmass = 14 scales the density so the capsules' masses sum to 14 kg:
  // mass_i = 14 * V_i / sum(V). The torso body holds the torso (from x = -0.5
  // to 0.5: half-length 0.5) and the head (0.15).
  const double torso_volume = CapsuleVolume(kCheetahRadius, 0.5) + CapsuleVolume(kCheetahRadius, 0.15);
  const double density = 14.0 / testing::CheetahVolume();
  const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
  ASSERT_GE(torso, 0);
  // The model's masses are MuJoCo's arithmetic of the same formula: equal up to rounding.
  EXPECT_NEAR(m.body_mass[torso], density * torso_volume, 1e-12);
  EXPECT_NEAR(m.body_mass[torso], 6.2502, 1e-4);  // The same by hand (docs/envs.md's table).
  double total = 0.0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 14.0, 1e-12);
  testing::ExpectGymCheetahLimbs(m, density);
  for (int g = 0; g < m.ngeom; ++g) EXPECT_EQ(m.geom_friction[3 * g], 0.4);
}

TEST(HalfCheetah, FwdBwdSharesGymsIntegrator) {
  HalfCheetahFwdBwdEnv fwd_bwd;  // The same asset: the paper's task runs on Gym's physics too.
  EXPECT_EQ(fwd_bwd.Model().opt.integrator, mjINT_EULER);
  EXPECT_EQ(fwd_bwd.Model().opt.timestep, 0.01);
}

TEST(HalfCheetah, RewardIsForwardVelocityMinusTenthOfSquaredAction) {
  HalfCheetahEnv env;
  env.Reset(4);
  Eigen::VectorXd a(6);
  // |a|^2 of each scripted action by hand; the third is clipped to (1, -1, 0.5, 0.5, 0.5, 0.5) first.
  const std::vector<std::pair<std::vector<double>, double>> script = {
      {{0.5, -0.2, 1.0, 0.0, -1.0, 0.3}, 2.38},
      {{-0.7, 0.4, 0.1, 0.9, -0.3, -0.6}, 1.92},
      {{2.0, -3.0, 0.5, 0.5, 0.5, 0.5}, 3.0},
      {{0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, 0.0},
  };
  for (const auto& [action, squared_norm] : script) {
    for (int i = 0; i < 6; ++i) a[i] = action[i];
    const double x_before = env.Data().qpos[0];
    const StepResult& r = env.Step(a);
    const double vx = (env.Data().qpos[0] - x_before) / 0.05;
    // |reward| is a few units; 1e-12 allows the rounding of two evaluation orders.
    EXPECT_NEAR(r.reward, vx - 0.1 * squared_norm, 1e-12);
    EXPECT_EQ(r.task_reward, vx);
  }
}

TEST(HalfCheetah, OneTaskThousandStepsNoTermination) {
  HalfCheetahEnv env;
  const Eigen::VectorXd o = env.Reset(2);
  EXPECT_EQ(env.Task().id, 0);
  EXPECT_EQ(env.Task().description, "forward");
  for (int i = 0; i < 9; ++i) EXPECT_EQ(o[8 + i], env.Data().qvel[i]);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(6, 0.5);
  for (int t = 1; t <= 1000; ++t) {
    const StepResult& r = env.Step(a);
    ASSERT_FALSE(r.terminated) << "step " << t;
    ASSERT_FALSE(r.task.switched) << "step " << t;
    ASSERT_EQ(r.task.description, "forward");
    ASSERT_EQ(r.truncated, t == 1000) << "step " << t;
  }
  EXPECT_FALSE(env.IsTerminal(Eigen::VectorXd::Constant(17, 1e6)));
}

// Gym: qpos = init_qpos + U(-0.1, 0.1), qvel = 0.1 * N(0, 1) (half_cheetah_v4.py: reset_model).
TEST(HalfCheetah, ResetNoiseIsUniformOnQposGaussianOnQvel) {
  HalfCheetahEnv env;
  const testing::NoiseExtent e = testing::ResetNoiseExtent(env, 50, testing::Qpos0(env.Model()));
  EXPECT_LE(e.max_qpos, 0.1);
  EXPECT_GT(e.max_qpos, 0.09);  // 450 uniform draws reach the edge.
  EXPECT_GT(e.max_qvel, 0.1);   // A uniform U(-0.1, 0.1) never would.
  // The standard deviation of 450 N(0, 0.1^2) draws is within 0.1 +- 0.02 (about 6 standard errors).
  EXPECT_NEAR(e.rms_qvel, 0.1, 0.02);
}


TEST(HalfCheetah, RejectsTaskSwitching) {
  MujocoEnvSettings s = HalfCheetahEnv::DefaultSettings();
  s.switch_clock = SwitchClock::kSimulatedTime;
  try {
    HalfCheetahEnv env(s);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("switch_clock"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace m3po::envs
