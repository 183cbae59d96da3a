// hopper = Gymnasium's Hopper-v4. The reference numbers below are Gym's
// hopper.xml and hopper_v4.py, written here by hand; masses are derived from
// the capsule sizes, and Gym's step is replayed with raw MuJoCo calls.
#include "envs/hopper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::CapsuleVolume;

constexpr double kDeg = M_PI / 180.0;

// Gym's Hopper-v4 is_healthy, written from hopper_v4.py: z, angle = qpos[1:3];
// every entry of state_vector()[2:] = (qpos[2:], qvel) in (-100, 100),
// 0.7 < z < inf, -0.2 < angle < 0.2.
bool GymIsHealthy(const mjModel& m, const mjData& d) {
  for (int i = 2; i < m.nq; ++i) {
    if (!(d.qpos[i] > -100.0 && d.qpos[i] < 100.0)) return false;
  }
  for (int i = 0; i < m.nv; ++i) {
    if (!(d.qvel[i] > -100.0 && d.qvel[i] < 100.0)) return false;
  }
  const double z = d.qpos[1], angle = d.qpos[2];
  return z > 0.7 && z < INFINITY && angle > -0.2 && angle < 0.2;
}

TEST(Hopper, ModelConstantsAreGyms) {
  HopperEnv env;
  const mjModel& m = env.Model();
  testing::ExpectSimulation(env, mjINT_RK4, 0.002, 4, 0.008, 1000);
  ASSERT_EQ(m.nq, 6);
  ASSERT_EQ(m.nu, 3);
  // Gym's init_qpos is MjData's initial qpos = qpos0: rootz's ref puts 1.25 there.
  const double init_qpos[6] = {0, 1.25, 0, 0, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m.qpos0[i], init_qpos[i]) << i;

  // Density 1000 (MuJoCo's default) times the capsule volume; half-lengths are
  // half of each fromto's length: torso 1.45 - 1.05, thigh 1.05 - 0.6, leg 0.6 - 0.1, foot 0.26 + 0.13.
  const std::vector<testing::CapsuleBody> parts = {
      {"torso", 0.05, 0.2, 3.6652, 0.9},
      {"thigh", 0.05, 0.225, 4.0579, 0.9},
      {"leg", 0.04, 0.25, 2.7814, 0.9},
      {"foot", 0.06, 0.195, 5.3156, 2.0},
  };
  testing::ExpectCapsuleBodies(m, parts);
  for (const testing::CapsuleBody& p : parts) {
    SCOPED_TRACE(p.body);
    const int g = m.body_geomadr[mj_name2id(&m, mjOBJ_BODY, p.body)];
    EXPECT_EQ(m.geom_condim[g], 1);
    EXPECT_EQ(m.geom_margin[g], 0.001);
  }
  const int floor = mj_name2id(&m, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m.geom_friction[3 * floor], 1.0);  // MuJoCo's default: it wins the max against 0.9.
  EXPECT_EQ(m.geom_condim[floor], 3);

  for (const char* root : {"rootx", "rootz", "rooty"}) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, root);
    ASSERT_GE(j, 0) << root;
    EXPECT_FALSE(m.jnt_limited[j]) << root;
    EXPECT_EQ(m.dof_armature[m.jnt_dofadr[j]], 0.0) << root;
    EXPECT_EQ(m.dof_damping[m.jnt_dofadr[j]], 0.0) << root;
  }
  const std::vector<std::pair<const char*, std::pair<double, double>>> hinges = {
      {"thigh_joint", {-150 * kDeg, 0.0}}, {"leg_joint", {-150 * kDeg, 0.0}}, {"foot_joint", {-45 * kDeg, 45 * kDeg}}};
  for (int k = 0; k < 3; ++k) {
    const auto& [name, range] = hinges[k];
    SCOPED_TRACE(name);
    const int j = mj_name2id(&m, mjOBJ_JOINT, name);
    ASSERT_GE(j, 0);
    EXPECT_TRUE(m.jnt_limited[j]);
    EXPECT_NEAR(m.jnt_range[2 * j], range.first, 1e-15);
    EXPECT_NEAR(m.jnt_range[2 * j + 1], range.second, 1e-15);
    EXPECT_EQ(m.dof_armature[m.jnt_dofadr[j]], 1.0);
    EXPECT_EQ(m.dof_damping[m.jnt_dofadr[j]], 1.0);
    EXPECT_EQ(m.jnt_stiffness[j], 0.0);
    EXPECT_EQ(m.actuator_trnid[2 * k], j);  // Actuators in joint order: thigh, leg, foot.
    EXPECT_EQ(m.actuator_gear[6 * k], 200.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * k], -1.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * k + 1], 1.0);
  }

  // Gym's global coordinates, compiled to local frames, put everything back
  // where the file says: hinge anchors and capsule centres at qpos0.
  DataPtr d = MakeData(&m);
  mj_forward(&m, d.get());
  const std::vector<std::pair<const char*, Eigen::Vector3d>> anchors = {
      {"rooty", {0, 0, 1.25}}, {"thigh_joint", {0, 0, 1.05}}, {"leg_joint", {0, 0, 0.6}}, {"foot_joint", {0, 0, 0.1}}};
  for (const auto& [name, at] : anchors) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, name);
    EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * j) - at).norm(), 1e-12) << name;
  }
  const std::vector<std::pair<const char*, Eigen::Vector3d>> centres = {{"torso_geom", {0, 0, 1.25}},
                                                                        {"thigh_geom", {0, 0, 0.825}},
                                                                        {"leg_geom", {0, 0, 0.35}},
                                                                        {"foot_geom", {0.065, 0, 0.1}}};
  for (const auto& [name, at] : centres) {
    const int g = mj_name2id(&m, mjOBJ_GEOM, name);
    EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g) - at).norm(), 1e-12) << name;
  }
}

TEST(Hopper, RewardIsForwardVelocityPlusOneMinusMilliSquaredAction) {
  HopperEnv env;
  env.Reset(6);
  // |a|^2 by hand; the third action is clipped to (1, 0, -1) first.
  const std::vector<std::pair<Eigen::Vector3d, double>> script = {
      {{0.5, -0.3, 0.8}, 0.98}, {{-1.0, 0.2, 0.1}, 1.05}, {{3.0, 0.0, -2.0}, 2.0}, {{0.0, 0.0, 0.0}, 0.0}};
  for (const auto& [a, squared_norm] : script) {
    const double x_before = env.Data().qpos[0];
    const StepResult& r = env.Step(a);
    ASSERT_FALSE(r.terminated);
    const double vx = (env.Data().qpos[0] - x_before) / 0.008;
    EXPECT_NEAR(r.reward, vx + 1.0 - 1e-3 * squared_norm, 1e-12);  // Rounding of two evaluation orders.
    EXPECT_EQ(r.task_reward, vx);
    EXPECT_EQ(r.task.description, "forward");
  }
}

// Gym's MujocoEnv, step for step with raw MuJoCo: reset_model + set_state
// (mj_resetData, qpos/qvel written, mj_forward), then per step ctrl = action
// and frame_skip mj_steps; obs = (qpos[1:], clip(qvel, -10, 10)). The env must
// give the same observations bit for bit, and Gym's reward and termination.
// Several episodes: a missing mj_forward at reset shows only where the start
// has an active constraint, whose solve begins at the warm start (the thigh and
// leg start at their upper limit 0; 39% of noisy starts differ without it).
TEST(Hopper, StepsAsGymsCallSequence) {
  HopperEnv env;
  const mjModel& m = env.Model();
  DataPtr d = MakeData(&m);
  Eigen::Vector3d a;
  int compared = 0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    env.Reset(seed);
    mj_resetData(&m, d.get());
    std::copy(env.Data().qpos, env.Data().qpos + m.nq, d->qpos);
    std::copy(env.Data().qvel, env.Data().qvel + m.nv, d->qvel);
    mj_forward(&m, d.get());
    for (int t = 0; t < 1000; ++t, ++compared) {
      for (int i = 0; i < 3; ++i) a[i] = 0.9 * std::sin(0.07 * t + 2.0 * i + static_cast<double>(seed));
      const double x_before = d->qpos[0];
      for (int i = 0; i < 3; ++i) d->ctrl[i] = a[i];
      for (int k = 0; k < 4; ++k) mj_step(&m, d.get());
      const StepResult& r = env.Step(a);
      for (int i = 0; i < 5; ++i) ASSERT_EQ(r.obs[i], d->qpos[i + 1]) << "seed " << seed << " step " << t;
      for (int i = 0; i < 6; ++i) {
        ASSERT_EQ(r.obs[5 + i], std::clamp(d->qvel[i], -10.0, 10.0)) << "seed " << seed << " step " << t;
      }
      const double ctrl_cost = 1e-3 * (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      EXPECT_NEAR(r.reward, (d->qpos[0] - x_before) / 0.008 + 1.0 - ctrl_cost, 1e-12) << "seed " << seed;
      ASSERT_EQ(r.terminated, !GymIsHealthy(m, *d)) << "seed " << seed << " step " << t;
      if (r.terminated) break;
    }
  }
  EXPECT_GT(compared, 100);  // Real episodes were compared, not just their first steps.
}

// Tipped backwards (torso angular velocity 3 rad/s) and unactuated, it falls:
// every step's terminated is Gym's rule evaluated here, the observation rule agrees.
TEST(Hopper, FallingTerminatesOnTheStepGymWould) {
  HopperEnv env;
  env.Reset(1);
  env.MutableData().qvel[2] = 3.0;
  int t = 1;
  for (; t <= 200; ++t) {
    const StepResult& r = env.Step(Eigen::Vector3d::Zero());
    ASSERT_FALSE(r.physics_error);
    EXPECT_EQ(r.terminated, !GymIsHealthy(env.Model(), env.Data())) << "step " << t;
    EXPECT_EQ(env.IsTerminal(r.obs), r.terminated) << "step " << t;
    EXPECT_NEAR(r.reward - r.task_reward, 1.0, 1e-12) << "step " << t;  // The bonus is paid on the last step too.
    if (r.terminated) break;
  }
  ASSERT_LE(t, 200) << "never fell";
  EXPECT_GT(t, 1);
  EXPECT_GE(std::abs(env.Data().qpos[2]), 0.2);  // It ended by tipping over, as it was pushed to.
  EXPECT_THROW(env.Step(Eigen::Vector3d::Zero()), std::logic_error);
}

// Gym's rule bounds the unclipped velocities; the observation clips them to
// +-10, so IsTerminal(obs) cannot see a rootx velocity of 150 m/s but the env
// must end the episode. In the air nothing slows the slide: qvel[0] stays put.
TEST(Hopper, UnclippedVelocityBeyondHundredTerminates) {
  HopperEnv env;
  for (const double v : {150.0, 99.0, -150.0}) {
    SCOPED_TRACE(v);
    env.Reset(2);
    env.MutableData().qvel[0] = v;
    const StepResult& r = env.Step(Eigen::Vector3d::Zero());
    ASSERT_FALSE(r.physics_error);
    ASSERT_NEAR(env.Data().qvel[0], v, 0.5);
    EXPECT_EQ(r.obs[5], std::clamp(v, -10.0, 10.0));
    EXPECT_FALSE(env.IsTerminal(r.obs));
    EXPECT_EQ(r.terminated, std::abs(v) >= 100.0);
    EXPECT_EQ(r.terminated, !GymIsHealthy(env.Model(), env.Data()));
  }
}

TEST(Hopper, ObservationRuleIsGymsOnTheObservation) {
  HopperEnv env;
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(11);
  obs[0] = 1.25;
  EXPECT_FALSE(env.IsTerminal(obs));
  const auto with = [&](int i, double x) {
    Eigen::VectorXd o = obs;
    o[i] = x;
    return env.IsTerminal(o);
  };
  // Every bound is strict.
  EXPECT_TRUE(with(0, 0.7));
  EXPECT_FALSE(with(0, 0.7000001));
  EXPECT_TRUE(with(0, INFINITY));  // Gym's z < inf.
  EXPECT_FALSE(with(0, 150.0));    // Height is bounded below only.
  EXPECT_TRUE(with(1, 0.2));
  EXPECT_TRUE(with(1, -0.2));
  EXPECT_FALSE(with(1, -0.1999));
  EXPECT_TRUE(with(3, 100.0));
  EXPECT_TRUE(with(3, -100.0));  // Gym's range is two-sided (MBPO's code drops the lower bound).
  EXPECT_FALSE(with(3, -99.9));
  EXPECT_TRUE(with(10, std::nan("")));
  EXPECT_TRUE(with(0, std::nan("")));
  EXPECT_THROW(env.IsTerminal(Eigen::VectorXd::Zero(12)), std::invalid_argument);
}

// Gym: qpos = init_qpos + U(-5e-3, 5e-3), qvel = U(-5e-3, 5e-3) (hopper_v4.py: reset_model).
TEST(Hopper, ResetNoiseIsUniformOnBoth) {
  HopperEnv env;
  for (uint64_t seed = 0; seed < 50; ++seed) EXPECT_FALSE(env.IsTerminal(env.Reset(seed)));
  testing::ExpectUniformResetNoise(env, 50, 5e-3);  // 300 draws each.
}


}  // namespace
}  // namespace m3po::envs
