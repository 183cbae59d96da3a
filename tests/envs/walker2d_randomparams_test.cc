// walker2d-randomparams = rand_param_envs' Walker2DRandParamsEnv on Gym's
// walker. The reference numbers below are Gym's walker2d.xml and
// walker_rand_params.py, written here by hand; masses are derived from the
// capsule sizes.
#include "envs/walker2d_randomparams.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::CapsuleVolume;

constexpr double kDeg = M_PI / 180.0;

TEST(Walker2dRandomParams, ModelConstantsAreGyms) {
  Walker2dRandomParamsEnv env;
  const mjModel& m = env.Model();
  // rand_param_envs: RandomEnv(log_scale_limit, 'walker2d.xml', 5); the file: RK4 at 0.002 s.
  testing::ExpectSimulation(env, mjINT_RK4, 0.002, 5, 0.01, 1000);
  ASSERT_EQ(m.nq, 9);
  ASSERT_EQ(m.nu, 6);
  const double init_qpos[9] = {0, 1.25, 0, 0, 0, 0, 0, 0, 0};  // rootz's ref 1.25.
  for (int i = 0; i < 9; ++i) EXPECT_EQ(m.qpos0[i], init_qpos[i]) << i;
  // Density 1000 times the capsule volume; half-lengths from the fromto's: torso 1.45 - 1.05,
  // thigh 1.05 - 0.6, leg 0.6 - 0.1, foot 0 - 0.2. Friction 0.9, the left foot's 1.9.
  testing::ExpectCapsuleBodies(m, {
      {"torso", 0.05, 0.2, 3.6652, 0.9},     {"thigh", 0.05, 0.225, 4.0579, 0.9},
      {"leg", 0.04, 0.25, 2.7814, 0.9},      {"foot", 0.06, 0.1, 3.1667, 0.9},
      {"thigh_left", 0.05, 0.225, 4.0579, 0.9}, {"leg_left", 0.04, 0.25, 2.7814, 0.9},
      {"foot_left", 0.06, 0.1, 3.1667, 1.9},
  });
  const int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m.geom_friction[3 * floor], 0.7);  // The default class's; the robot's larger values win.
  const std::vector<std::pair<const char*, double>> hinges = {
      {"thigh_joint", -150}, {"leg_joint", -150}, {"foot_joint", -45},
      {"thigh_left_joint", -150}, {"leg_left_joint", -150}, {"foot_left_joint", -45}};
  for (int k = 0; k < 6; ++k) {
    SCOPED_TRACE(hinges[k].first);
    const int j = mj_name2id(&m, mjOBJ_JOINT, hinges[k].first);
    ASSERT_GE(j, 0);
    EXPECT_NEAR(m.jnt_range[2 * j], hinges[k].second * kDeg, 1e-15);
    EXPECT_NEAR(m.jnt_range[2 * j + 1], hinges[k].second == -45 ? 45 * kDeg : 0.0, 1e-15);
    EXPECT_EQ(m.dof_armature[m.jnt_dofadr[j]], 0.01);
    EXPECT_EQ(m.dof_damping[m.jnt_dofadr[j]], 0.1);
    EXPECT_EQ(m.actuator_trnid[2 * k], j);
    EXPECT_EQ(m.actuator_gear[6 * k], 100.0);
  }
  // Global coordinates compiled to local frames put the hinges where the file says.
  DataPtr d = MakeData(&m);
  mj_forward(&m, d.get());
  const std::vector<std::pair<const char*, double>> anchors = {
      {"rooty", 1.25}, {"thigh_joint", 1.05}, {"leg_joint", 0.6}, {"foot_joint", 0.1}, {"foot_left_joint", 0.1}};
  for (const auto& [name, z] : anchors) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, name);
    EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * j) - Eigen::Vector3d(0, 0, z)).norm(), 1e-12)
        << name;
  }
}

TEST(Walker2dRandomParams, ParametersScaleTheModelAndRefreshConstants) {
  Walker2dRandomParamsEnv env;
  ModelPtr nominal = LoadModelFile("walker2d.xml");
  const int torso = mj_name2id(nominal.get(), mjOBJ_BODY, "torso");
  for (uint64_t seed = 0; seed < 5; ++seed) {
    env.Reset(seed);
    const double ms = env.TorsoMassScale(), fs = env.FrictionScale();
    EXPECT_GE(ms, std::pow(1.5, -3.0));
    EXPECT_LE(ms, std::pow(1.5, 3.0));
    EXPECT_GE(fs, std::pow(1.5, -3.0));
    EXPECT_LE(fs, std::pow(1.5, 3.0));
    const mjModel& m = env.Model();
    EXPECT_DOUBLE_EQ(m.body_mass[torso], nominal->body_mass[torso] * ms);
    EXPECT_DOUBLE_EQ(m.body_inertia[3 * torso + 1], nominal->body_inertia[3 * torso + 1] * ms);
    for (int g = 0; g < m.ngeom; ++g) EXPECT_DOUBLE_EQ(m.geom_friction[3 * g], nominal->geom_friction[3 * g] * fs);
    // mj_setConst ran: the world's subtree mass is the new total, computed here by summation.
    double total = 0.0;
    for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
    EXPECT_NEAR(m.body_subtreemass[0], total, 1e-12 * total);
  }
}

// dt 0.01 s: 10-20 s are U{1000..2000} steps, so a 1000-step (10 s) episode
// redraws at reset only. The mechanism is checked with 0.03-0.07 s (U{3..7});
// a redraw must change the parameters and keep the physics state.
TEST(Walker2dRandomParams, RedrawnOnSchedule) {
  EXPECT_NE(Walker2dRandomParamsEnv().Spec().task_process.find("U{1000..2000} steps (10-20 s"), std::string::npos);
  MujocoEnvSettings s = Walker2dRandomParamsEnv::DefaultSettings();
  s.switch_min_seconds = 0.03;
  s.switch_max_seconds = 0.07;
  Walker2dRandomParamsEnv env(s);
  env.Reset(3);
  double ms = env.TorsoMassScale(), fs = env.FrictionScale();
  int last = 0, switches = 0;
  for (int t = 1; t <= 80; ++t) {
    const Eigen::VectorXd qpos_before = testing::QposOf(env);
    const StepResult& r = env.Step(Eigen::VectorXd::Zero(6));
    if (r.task.switched) {
      EXPECT_NE(env.TorsoMassScale(), ms);
      EXPECT_NE(env.FrictionScale(), fs);
      EXPECT_GE(t - last, 3);
      EXPECT_LE(t - last, 7);
      EXPECT_EQ(r.task.id, ++switches);
      ms = env.TorsoMassScale();
      fs = env.FrictionScale();
      last = t;
      // mj_setConst ran at the redraw, yet the state moved on from where it was
      // (one 10 ms step: well under 0.1 in every coordinate), not from qpos0.
      EXPECT_LT((testing::QposOf(env) - qpos_before).cwiseAbs().maxCoeff(), 0.1);
    }
    if (r.terminated) break;
  }
  EXPECT_GE(switches, 5);
}

TEST(Walker2dRandomParams, TerminationRule) {
  Walker2dRandomParamsEnv env;
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(17);
  obs[0] = 1.25;
  EXPECT_FALSE(env.IsTerminal(obs));
  // Strict bounds on height and angle; velocities do not end the episode (rand_param_envs reads
  // height and angle only).
  testing::ExpectTerminal(env, obs, {{0, 0.8, true}, {0, 2.0, true}, {0, 0.81, false}, {1, 1.0, true},
                                     {1, -0.99, false}, {16, 1e6, false}});
  // Without actuation it falls within its 1000 steps (10 s).
  env.Reset(1);
  bool terminated = false;
  for (int t = 0; t < 1000 && !terminated; ++t) terminated = env.Step(Eigen::VectorXd::Zero(6)).terminated;
  EXPECT_TRUE(terminated);
}

// rand_param_envs: r = vx + 1 - 1e-3 |a|^2, observation (qpos[1:], clip(qvel, -10, 10)).
TEST(Walker2dRandomParams, RewardAndClippedObservation) {
  Walker2dRandomParamsEnv env;
  env.Reset(2);
  env.MutableData().qvel[0] = 15.0;  // Beyond the clip: the observation shows 10.
  Eigen::VectorXd a(6);
  a << 0.5, -0.3, 0.8, 0.5, -0.3, 0.8;  // |a|^2 = 2 * 0.98 by hand.
  const double x0 = env.Data().qpos[0];
  const StepResult& r = env.Step(a);
  const double vx = (env.Data().qpos[0] - x0) / 0.01;
  EXPECT_GT(vx, 10.0);
  EXPECT_NEAR(r.reward, vx + 1.0 - 1e-3 * 1.96, 1e-12);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(r.obs[i], env.Data().qpos[i + 1]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(r.obs[8 + i], std::clamp(env.Data().qvel[i], -10.0, 10.0));
  EXPECT_EQ(r.obs[8], 10.0);
}

TEST(Walker2dRandomParams, ResetNoiseIsUniformOnBoth) {
  Walker2dRandomParamsEnv env;
  // rand_param_envs: qpos0 + U(-5e-3, 5e-3), qvel U(-5e-3, 5e-3); 360 draws each.
  testing::ExpectUniformResetNoise(env, 40, 5e-3);
}


}  // namespace
}  // namespace m3po::envs
