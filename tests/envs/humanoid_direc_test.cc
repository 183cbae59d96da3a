// humanoid-direc = PEARL's humanoid-dir on Gym's humanoid. The reference
// numbers below are Gym's humanoid.xml and PEARL's humanoid_dir.py, written
// here by hand; masses are derived from the geom sizes.
#include "envs/humanoid_direc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::CapsuleVolume;
using testing::SeedWhere;
using testing::SphereVolume;

constexpr double kDeg = M_PI / 180.0;

TEST(HumanoidDirec, ModelConstantsAreGyms) {
  HumanoidDirecEnv env;
  const mjModel& m = env.Model();
  testing::ExpectSimulation(env, mjINT_RK4, 0.003, 5, 0.015, 1000);
  EXPECT_EQ(m.opt.solver, mjSOL_PGS);
  EXPECT_EQ(m.opt.iterations, 50);
  ASSERT_EQ(m.nq, 24);
  ASSERT_EQ(m.nv, 23);
  ASSERT_EQ(m.nu, 17);
  // Density 1000: the torso body holds torso1 (capsule r 0.07, length 0.14), the head (sphere r 0.09)
  // and uwaist (capsule r 0.06, length 0.12); a foot is a sphere of r 0.075; the right shin a capsule
  // r 0.049 of length 0.3.
  const auto mass = [&m](const char* body) { return m.body_mass[mj_name2id(&m, mjOBJ_BODY, body)]; };
  EXPECT_NEAR(mass("torso"), 1000 * (CapsuleVolume(0.07, 0.07) + SphereVolume(0.09) + CapsuleVolume(0.06, 0.06)),
              1e-12);
  EXPECT_NEAR(mass("torso"), 8.9075, 1e-4);  // By hand.
  EXPECT_NEAR(mass("right_foot"), 1000 * SphereVolume(0.075), 1e-12);
  EXPECT_NEAR(mass("right_shin"), 1000 * CapsuleVolume(0.049, 0.15), 1e-12);
  double total = 0.0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 42.116, 1e-3);
  // Gym's gears in its actuator order and the ranges that differ left and right.
  const std::vector<std::pair<const char*, double>> gears = {
      {"abdomen_y", 100},      {"abdomen_z", 100},       {"abdomen_x", 100},   {"right_hip_x", 100},
      {"right_hip_z", 100},    {"right_hip_y", 300},     {"right_knee", 200},  {"left_hip_x", 100},
      {"left_hip_z", 100},     {"left_hip_y", 300},      {"left_knee", 200},   {"right_shoulder1", 25},
      {"right_shoulder2", 25}, {"right_elbow", 25},      {"left_shoulder1", 25}, {"left_shoulder2", 25},
      {"left_elbow", 25}};
  for (int a = 0; a < 17; ++a) {
    SCOPED_TRACE(gears[a].first);
    EXPECT_EQ(m.actuator_trnid[2 * a], mj_name2id(&m, mjOBJ_JOINT, gears[a].first));
    EXPECT_EQ(m.actuator_gear[6 * a], gears[a].second);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a], -0.4);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a + 1], 0.4);
  }
  const auto range_lo = [&m](const char* joint) { return m.jnt_range[2 * mj_name2id(&m, mjOBJ_JOINT, joint)]; };
  EXPECT_NEAR(range_lo("right_hip_y"), -110 * kDeg, 1e-15);
  EXPECT_NEAR(range_lo("left_hip_y"), -120 * kDeg, 1e-15);
  EXPECT_NEAR(range_lo("right_knee"), -160 * kDeg, 1e-15);
  EXPECT_EQ(m.ntendon, 2);
  const int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
  EXPECT_EQ(m.geom_friction[3 * floor], 1.0);
  EXPECT_EQ(m.geom_condim[floor], 3);
  EXPECT_EQ(m.geom_condim[mj_name2id(&m, mjOBJ_GEOM, "head")], 1);
}

// PEARL: 1.25 * d * vx - 0.1 |a|^2 - min(0.5e-6 * sum(cfrc_ext^2), 10) + 5, vx the
// whole model's centre of mass displacement / dt (summed by the test).
TEST(HumanoidDirec, RewardIsPearlsHumanoidDir) {
  HumanoidDirecEnv env;
  for (const double d : {1.0, -1.0}) {
    env.Reset(SeedWhere(env, [d](auto& e) { return e.Direction() == d; }));
    const Eigen::VectorXd a = Eigen::VectorXd::Constant(17, 0.5);  // Clipped to 0.4: |a|^2 = 17 * 0.16.
    double impacts = 0.0;
    for (int t = 0; t < 40; ++t) {
      const double x0 = testing::SubtreeCom(env.Model(), testing::QposOf(env), 0).x();
      const StepResult& r = env.Step(a);
      if (r.terminated) break;
      const double vx = (testing::SubtreeCom(env.Model(), testing::QposOf(env), 0).x() - x0) / 0.015;
      double sq = 0.0;
      for (int i = 0; i < 6 * env.Model().nbody; ++i) sq += env.Data().cfrc_ext[i] * env.Data().cfrc_ext[i];
      const double impact = std::min(0.5e-6 * sq, 10.0);
      impacts += impact;
      // Rounding: two summation orders of the centre of mass, over dt, times 1.25.
      EXPECT_NEAR(r.task_reward, 1.25 * d * vx, 1e-9) << t;
      EXPECT_NEAR(r.reward, 1.25 * d * vx - 0.1 * 17 * 0.16 - impact + 5.0, 1e-9) << t;
    }
    EXPECT_GT(impacts, 0.0);  // It lands: the contact forces reach the reward.
  }
}

TEST(HumanoidDirec, PushAlongDirectionIsRewarded) {
  HumanoidDirecEnv env;
  for (double d : {1.0, -1.0}) {
    for (double push : {1.0, -1.0}) {
      env.Reset(SeedWhere(env, [d](auto& e) { return e.Direction() == d; }));
      env.MutableData().qvel[0] = push;
      double sum = 0.0;
      for (int t = 0; t < 3; ++t) sum += env.Step(Eigen::VectorXd::Zero(17)).task_reward;
      EXPECT_GT(sum * d * push, 0.0) << d << " " << push;
    }
  }
}

TEST(HumanoidDirec, ObservationLayoutAndTermination) {
  HumanoidDirecEnv env;
  const Eigen::VectorXd o = env.Reset(1);
  ASSERT_EQ(o.size(), 45);
  for (int i = 0; i < 22; ++i) EXPECT_EQ(o[i], env.Data().qpos[i + 2]);
  for (int i = 0; i < 23; ++i) EXPECT_EQ(o[22 + i], env.Data().qvel[i]);
  EXPECT_FALSE(env.IsTerminal(o));
  // PEARL: done = z < 1.0 or z > 2.0, so both bounds belong to the healthy range.
  testing::ExpectTerminal(env, o, {{0, 1.0, false}, {0, 2.0, false}, {0, 0.999, true}, {0, 2.001, true},
                                   {0, std::nan(""), true}});
  // Unactuated, it collapses: z drops below 1.0 well within the episode.
  bool terminated = false;
  int t = 0;
  for (; t < 1000 && !terminated; ++t) terminated = env.Step(Eigen::VectorXd::Zero(17)).terminated;
  EXPECT_TRUE(terminated);
  EXPECT_LT(t, 300);
}

// dt 0.015 s: 10-20 s are U{667..1333} steps. The unactuated humanoid falls
// within ~100 steps, so the mechanism is checked with 0.045-0.105 s (U{3..7}).
TEST(HumanoidDirec, DirectionFlipsOnSchedule) {
  EXPECT_NE(HumanoidDirecEnv().Spec().task_process.find("U{667..1333} steps (10-20 s"), std::string::npos);
  MujocoEnvSettings s = HumanoidDirecEnv::DefaultSettings();
  s.switch_min_seconds = 0.045;
  s.switch_max_seconds = 0.105;
  HumanoidDirecEnv fast(s);
  int n = 0;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    for (int gap : testing::SwitchGaps(fast, seed, 100)) {
      EXPECT_GE(gap, 3);
      EXPECT_LE(gap, 7);
      ++n;
    }
  }
  EXPECT_GE(n, 10);
}

TEST(HumanoidDirec, ResetNoiseIsUniformOnBoth) {
  HumanoidDirecEnv env;
  // Gym's Humanoid: qpos0 + U(-0.01, 0.01), qvel U(-0.01, 0.01); 400+ draws each.
  testing::ExpectUniformResetNoise(env, 20, 0.01);
}


// The position stage reused across steps: the same physics as Gym's
// do_simulation (ctrl = action, then 5 mj_steps), bit for bit until it falls.
TEST(HumanoidDirec, StepsAsGymsCallSequence) {
  HumanoidDirecEnv env;
  Eigen::VectorXd a(17);
  const int compared = testing::ExpectReplaysWithMjStep(env, 2, 200, [&a](int t) -> const Eigen::VectorXd& {
    for (int i = 0; i < 17; ++i) a[i] = 0.4 * std::sin(0.2 * t + i);
    return a;
  });
  EXPECT_GT(compared, 40);
}

}  // namespace
}  // namespace m3po::envs
