// ant-crippled-leg = L2A's crippled ant. The crippling, the reward and the
// reset below are L2A's ant_env.py and rllab's MujocoEnv, written here by hand.
#include "envs/ant_crippled_leg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

// L2A's crippled_leg i masks these actuators (Gym's order hip_4, ankle_4, hip_1, ...)
// and shrinks these geoms (L2A's geom indices 3-4, 6-7, 9-10, 12-13).
struct CrippledLeg {
  int actuators[2];
  const char* thigh;
  const char* shin;
};
const CrippledLeg kLegs[4] = {{{2, 3}, "left_leg_geom", "left_ankle_geom"},
                              {{4, 5}, "right_leg_geom", "right_ankle_geom"},
                              {{6, 7}, "back_leg_geom", "third_ankle_geom"},
                              {{0, 1}, "rightback_leg_geom", "fourth_ankle_geom"}};

TEST(AntCrippledLeg, CrippledLegIsMaskedShrunkAndRed) {
  AntCrippledLegEnv env;
  const mjModel& m = env.Model();
  const double thigh_half = std::hypot(0.2, 0.2) / 2, shin_half = std::hypot(0.4, 0.4) / 2;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    env.Reset(seed);
    const int leg = env.CrippledLeg();
    env.Step(Eigen::VectorXd::Constant(8, 0.7));
    for (int i = 0; i < 8; ++i) {
      const bool masked = i == kLegs[leg].actuators[0] || i == kLegs[leg].actuators[1];
      EXPECT_EQ(env.Data().ctrl[i], masked ? 0.0 : 0.7) << "actuator " << i << " leg " << leg;
    }
    for (int l = 0; l < 4; ++l) {
      SCOPED_TRACE("leg " + std::to_string(l) + " crippled " + std::to_string(leg));
      const int thigh = mj_name2id(&m, mjOBJ_GEOM, kLegs[l].thigh), shin = mj_name2id(&m, mjOBJ_GEOM, kLegs[l].shin);
      ASSERT_GE(thigh, 0);
      ASSERT_GE(shin, 0);
      const double k = l == leg ? 0.5 : 1.0;  // L2A: radius and half-length halved.
      EXPECT_NEAR(m.geom_size[3 * thigh], 0.08 * k, 1e-15);
      EXPECT_NEAR(m.geom_size[3 * thigh + 1], thigh_half * k, 1e-15);
      EXPECT_NEAR(m.geom_size[3 * shin], 0.08 * k, 1e-15);
      EXPECT_NEAR(m.geom_size[3 * shin + 1], shin_half * k, 1e-15);
      // The thigh's centre is half its fromto, (0.1, 0.1) with the leg's signs; L2A moves the shin's
      // there, from its own centre half along (0.4, 0.4).
      const double sx = m.geom_pos[3 * thigh] > 0 ? 1 : -1, sy = m.geom_pos[3 * thigh + 1] > 0 ? 1 : -1;
      EXPECT_NEAR(m.geom_pos[3 * thigh], 0.1 * sx, 1e-15);
      EXPECT_NEAR(m.geom_pos[3 * thigh + 1], 0.1 * sy, 1e-15);
      EXPECT_NEAR(m.geom_pos[3 * shin], (l == leg ? 0.1 : 0.2) * sx, 1e-15);
      EXPECT_NEAR(m.geom_pos[3 * shin + 1], (l == leg ? 0.1 : 0.2) * sy, 1e-15);
      for (const int g : {thigh, shin}) {
        EXPECT_FLOAT_EQ(m.geom_rgba[4 * g], l == leg ? 1.0f : 0.8f);
        EXPECT_FLOAT_EQ(m.geom_rgba[4 * g + 1], l == leg ? 0.0f : 0.6f);
        EXPECT_FLOAT_EQ(m.geom_rgba[4 * g + 2], l == leg ? 0.0f : 0.4f);
      }
    }
  }
}

// The schedule mechanism with short gaps (3-7 steps at dt 0.05) to see many
// redraws cheaply; the default gaps are checked in DefaultScheduleGaps.
TEST(AntCrippledLeg, LegRedrawnToAnotherOnSchedule) {
  MujocoEnvSettings s = AntCrippledLegEnv::DefaultSettings();
  s.switch_min_seconds = 0.15;
  s.switch_max_seconds = 0.35;
  AntCrippledLegEnv env(s);
  EXPECT_NE(env.Spec().task_process.find("U{3..7}"), std::string::npos) << env.Spec().task_process;
  std::set<int> initial, redrawn;
  int switches = 0;
  for (uint64_t seed = 0; seed < 12; ++seed) {
    env.Reset(seed);
    initial.insert(env.CrippledLeg());
    int leg = env.CrippledLeg(), last = 0;
    for (int t = 1; t <= 60; ++t) {
      const StepResult& r = env.Step(Eigen::VectorXd::Zero(8));
      if (r.task.switched) {
        EXPECT_NE(env.CrippledLeg(), leg);
        redrawn.insert(env.CrippledLeg());
        EXPECT_GE(t - last, 3);
        EXPECT_LE(t - last, 7);
        leg = env.CrippledLeg();
        last = t;
        ++switches;
      }
      EXPECT_EQ(r.task.id, leg);
    }
  }
  // Seeds 0-11 are fixed, so this is deterministic; any leg missing would point at a biased draw.
  EXPECT_EQ(initial.size(), 4u);
  EXPECT_EQ(redrawn.size(), 4u);
  EXPECT_GE(switches, 12 * 60 / 7);
}

TEST(AntCrippledLeg, DefaultScheduleGaps) {
  AntCrippledLegEnv env;
  const std::vector<int> gaps = testing::SwitchGaps(env, 2, 1000);
  EXPECT_GE(gaps.size(), 2u);
  for (int gap : gaps) {
    EXPECT_GE(gap, 200);
    EXPECT_LE(gap, 400);
  }
}

// L2A: vx + 0.05 with vx the centre of mass's forward velocity (here its
// displacement / dt, summed by the test), no control or contact cost.
TEST(AntCrippledLeg, RewardIsCentreOfMassVelocityPlusSurvival) {
  AntCrippledLegEnv env;
  env.Reset(1);
  const int torso = mj_name2id(&env.Model(), mjOBJ_BODY, "torso");
  for (int t = 0; t < 30; ++t) {
    const double x0 = testing::SubtreeCom(env.Model(), testing::QposOf(env), torso).x();
    const StepResult& r = env.Step(Eigen::VectorXd::Constant(8, t % 2 ? 1.0 : -1.0));
    const double vx = (testing::SubtreeCom(env.Model(), testing::QposOf(env), torso).x() - x0) / 0.05;
    EXPECT_NEAR(r.task_reward, vx, 1e-10);  // Two summation orders of the centre of mass, over dt.
    EXPECT_NEAR(r.reward, vx + 0.05, 1e-10);
  }
}

TEST(AntCrippledLeg, StartsFromInitQposAndNeverTerminates) {
  MujocoEnvSettings s = AntCrippledLegEnv::DefaultSettings();
  s.qpos_noise.scale = 0.0;
  s.qvel_noise.scale = 0.0;
  AntCrippledLegEnv still(s);
  still.Reset(0);
  const double init_qpos[15] = {0, 0, 0.55, 1, 0, 0, 0, 0, 1, 0, -1, 0, -1, 0, 1};
  for (int i = 0; i < 15; ++i) EXPECT_EQ(still.Data().qpos[i], init_qpos[i]) << i;

  // rllab's noise: 0.01 N(0, 1) on qpos and 0.1 N(0, 1) on qvel; standard deviations of 40 x 11
  // and 40 x 14 draws within 20% (about 6 standard errors).
  AntCrippledLegEnv env;
  const testing::NoiseExtent e =
      testing::ResetNoiseExtent(env, 40, Eigen::Map<const Eigen::VectorXd>(init_qpos, 15));
  EXPECT_NEAR(e.rms_qpos, 0.01, 0.002);
  EXPECT_NEAR(e.rms_qvel, 0.1, 0.02);

  // L2A: done = False, even thrown upside down and off the ground.
  env.Reset(3);
  env.MutableData().qvel[2] = 8.0;
  env.MutableData().qvel[3] = 20.0;
  for (int t = 0; t < 100; ++t) ASSERT_FALSE(env.Step(Eigen::VectorXd::Zero(8)).terminated) << t;
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(27);
  obs[0] = 5.0;
  EXPECT_FALSE(env.IsTerminal(obs));
}

// RK4 with the position stage reused and the crippled leg redrawn mid-episode:
// the same physics as mj_step on the same model and controls, bit for bit.
TEST(AntCrippledLeg, StepsAsMjStep) {
  MujocoEnvSettings s = AntCrippledLegEnv::DefaultSettings();
  s.switch_min_seconds = 0.5;  // U{10..20}: several switches within the replay.
  s.switch_max_seconds = 1.0;
  AntCrippledLegEnv env(s);
  Eigen::VectorXd a(8);
  const int compared = testing::ExpectReplaysWithMjStep(env, 2, 100, [&a](int t) -> const Eigen::VectorXd& {
    for (int i = 0; i < 8; ++i) a[i] = std::sin(0.3 * t + i);
    return a;
  });
  EXPECT_EQ(compared, 200);
}

}  // namespace
}  // namespace m3po::envs
