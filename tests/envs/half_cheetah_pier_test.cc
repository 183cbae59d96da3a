// halfcheetah-pier = L2A's HalfCheetahBlocksEnv. The reference numbers below are
// L2A's half_cheetah_blocks.xml and half_cheetah_blocks_env.py, written here by
// hand; masses are derived from the sizes and settotalmass, not read from the model.
#include "envs/half_cheetah_pier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::CapsuleVolume;
using testing::kCheetahRadius;

// L2A's blocks: centre x and half-length along x (m); all 0.99 m wide, 0.05 m half-thick, centred 0.05 m up.
struct Block {
  double x, half_length;
};
const std::vector<Block> kBlocks = {{-8, 5.999}, {0, 1.999},  {4, 1.999},  {8, 1.999},
                                    {12, 1.999}, {16, 1.999}, {20, 1.999}, {42, 19.999}};

// settotalmass = 14 over everything: the blocks' 10 kg each and the cheetah's
// density-1000 capsules are scaled together.
double MassScale() { return 14.0 / (8 * 10.0 + 1000.0 * testing::CheetahVolume()); }

TEST(HalfCheetahPier, ModelConstantsAreL2As) {
  HalfCheetahPierEnv env;
  const mjModel& m = env.Model();
  // L2A's file: MuJoCo's default integrator, timestep 0.01; no frame_skip numeric, so rllab's MujocoEnv steps once.
  testing::ExpectSimulation(env, mjINT_EULER, 0.01, 1, 0.01, 1000);
  EXPECT_EQ(m.opt.gravity[2], -9.81);
  const double s = MassScale();
  EXPECT_NEAR(s, 0.13836, 1e-5);  // By hand: 14 / (80 + 21.1837).
  double total = 0.0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 14.0, 1e-12);

  for (int i = 0; i < 8; ++i) {
    SCOPED_TRACE(i);
    const std::string name = "block" + std::to_string(i);
    const int body = mj_name2id(&m, mjOBJ_BODY, name.c_str());
    const int joint = mj_name2id(&m, mjOBJ_JOINT, name.c_str());
    const int geom = mj_name2id(&m, mjOBJ_GEOM, name.c_str());
    ASSERT_GE(body, 0);
    ASSERT_GE(joint, 0);
    ASSERT_GE(geom, 0);
    EXPECT_NEAR(m.body_mass[body], 10.0 * s, 1e-12);
    EXPECT_EQ(m.body_pos[3 * body], kBlocks[i].x);
    EXPECT_EQ(m.body_pos[3 * body + 2], 0.05);
    EXPECT_EQ(m.geom_size[3 * geom], kBlocks[i].half_length);
    EXPECT_EQ(m.geom_size[3 * geom + 1], 0.99);
    EXPECT_EQ(m.geom_size[3 * geom + 2], 0.05);
    EXPECT_EQ(m.jnt_type[joint], mjJNT_SLIDE);
    EXPECT_EQ(m.jnt_qposadr[joint], i);  // The blocks come first, as in L2A's file.
    EXPECT_TRUE(m.jnt_limited[joint]);
    EXPECT_EQ(m.jnt_range[2 * joint], -0.15);
    EXPECT_EQ(m.jnt_range[2 * joint + 1], 0.15);
    EXPECT_EQ(m.jnt_stiffness[joint], 150.0);
    EXPECT_EQ(m.qpos_spring[m.jnt_qposadr[joint]], 0.0);
    EXPECT_EQ(m.dof_armature[m.jnt_dofadr[joint]], 0.1);
    EXPECT_EQ(m.geom_contype[geom], 1);
    EXPECT_EQ(m.geom_conaffinity[geom], 1);
    EXPECT_EQ(m.geom_friction[3 * geom], 0.4);  // As loaded; the env draws it per episode.
    EXPECT_EQ(m.geom_priority[geom], 1);
  }
  // 2 mm gaps: the pier runs from x = -14 to 62 m.
  EXPECT_NEAR(kBlocks[0].x - kBlocks[0].half_length, -13.999, 1e-12);
  EXPECT_NEAR(kBlocks[7].x + kBlocks[7].half_length, 61.999, 1e-12);
  const int water = mj_name2id(&m, mjOBJ_GEOM, "water");
  ASSERT_GE(water, 0);
  EXPECT_EQ(m.geom_contype[water], 0);  // Nothing stands on the water.
  EXPECT_EQ(m.geom_conaffinity[water], 0);

  // The cheetah: Gym's half-cheetah, its density 1000 scaled with the blocks (about 2.93 kg in all).
  const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
  ASSERT_GE(torso, 0);
  EXPECT_NEAR(m.body_subtreemass[torso], 1000.0 * s * testing::CheetahVolume(), 1e-12);
  EXPECT_NEAR(m.body_subtreemass[torso], 2.931, 1e-3);
  EXPECT_NEAR(m.body_mass[torso],
              1000.0 * s * (CapsuleVolume(kCheetahRadius, 0.5) + CapsuleVolume(kCheetahRadius, 0.15)), 1e-12);
  testing::ExpectGymCheetahLimbs(m, 1000.0 * s);
  EXPECT_EQ(m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "rootx")], 8);
}

TEST(HalfCheetahPier, BlockPropertiesDrawnPerEpisodeInRange) {
  HalfCheetahPierEnv env;
  env.Reset(1);
  const auto d1 = env.BlockDamping();
  const auto f1 = env.BlockFriction();
  const mjModel& m = env.Model();
  for (int b = 0; b < HalfCheetahPierEnv::kBlocks; ++b) {
    EXPECT_GE(d1[b], 0.0);
    EXPECT_LE(d1[b], 10.0);
    EXPECT_GE(f1[b], 0.2);
    EXPECT_LE(f1[b], 1.2);
    const std::string name = "block" + std::to_string(b);
    const int dof = m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, name.c_str())];
    const int geom = mj_name2id(&m, mjOBJ_GEOM, name.c_str());
    EXPECT_EQ(m.dof_damping[dof], d1[b]);
    EXPECT_EQ(m.geom_friction[3 * geom], f1[b]);
  }
  // Fixed within the episode: no switch in 1000 steps.
  EXPECT_TRUE(testing::SwitchGaps(env, 1, 1000).empty());
  EXPECT_EQ(env.BlockDamping(), d1);
  env.Reset(2);
  EXPECT_NE(env.BlockDamping(), d1);
  EXPECT_NE(env.BlockFriction(), f1);

  // L2A's task: damping only, friction left at 0.4.
  HalfCheetahPierSettings l2a;
  l2a.randomize_friction = false;
  HalfCheetahPierEnv damping_only(l2a);
  damping_only.Reset(1);
  for (double f : damping_only.BlockFriction()) EXPECT_EQ(f, 0.4);
  EXPECT_EQ(damping_only.BlockDamping(), d1);  // The same draws for the damping.
  EXPECT_EQ(damping_only.Task().description.find("friction"), std::string::npos);
}

// Unloaded, a block sags under its own weight to -m g / k on its spring (L2A's
// springref 0); the cheetah (2.93 kg) on block 1 would push it to -0.28 m, so
// it rests on the slide's lower limit -0.15 m, which L2A's soft limit
// (solimplimit 0 0.8 0.03) lets it pass by a little. Seeds where both blocks are
// well damped settle in 3 s.
TEST(HalfCheetahPier, UnloadedBlocksSagLoadedBlocksBottomOut) {
  HalfCheetahPierEnv env;
  env.Reset(testing::SeedWhere(env, [](auto& e) { return e.BlockDamping()[1] > 5 && e.BlockDamping()[7] > 5; }));
  for (int t = 0; t < 300; ++t) env.Step(Eigen::VectorXd::Zero(6));
  const double sag = 10.0 * MassScale() * 9.81 / 150.0;
  EXPECT_NEAR(sag, 0.0905, 1e-4);
  EXPECT_NEAR(env.Data().qpos[7], -sag, 2e-3);  // Block 7 (x = 22..62 m) carries nothing.
  EXPECT_LT(env.Data().qpos[1], -0.15);
  EXPECT_GT(env.Data().qpos[1], -0.2);
  EXPECT_NEAR(sag + 2.931 * 9.81 / 150, 0.282, 1e-3);  // Where the spring alone would hold block 1.
}

// L2A's reward: forward velocity of the cheetah's centre of mass - 0.05 |a|^2,
// here the centre of mass's displacement over the step / dt, summed by the
// test from body masses and positions.
TEST(HalfCheetahPier, RewardIsCentreOfMassVelocityMinusControlCost) {
  HalfCheetahPierEnv env;
  env.Reset(4);
  const int torso = mj_name2id(&env.Model(), mjOBJ_BODY, "torso");
  // |a|^2 of each scripted action by hand; the third is clipped to (1, -1, 0.5, 0.5, 0.5, 0.5) first.
  const std::vector<std::pair<std::vector<double>, double>> script = {
      {{0.5, -0.2, 1.0, 0.0, -1.0, 0.3}, 2.38},
      {{-0.7, 0.4, 0.1, 0.9, -0.3, -0.6}, 1.92},
      {{2.0, -3.0, 0.5, 0.5, 0.5, 0.5}, 3.0},
  };
  Eigen::VectorXd a(6);
  for (int rep = 0; rep < 10; ++rep) {
    for (const auto& [action, squared_norm] : script) {
      for (int i = 0; i < 6; ++i) a[i] = action[i];
      const double x_before = testing::SubtreeCom(env.Model(), testing::QposOf(env), torso).x();
      const StepResult& r = env.Step(a);
      const double vx = (testing::SubtreeCom(env.Model(), testing::QposOf(env), torso).x() - x_before) / 0.01;
      // |reward| is a few units; 1e-9 allows two summation orders of the centre of mass, divided by dt.
      EXPECT_NEAR(r.task_reward, vx, 1e-9);
      EXPECT_NEAR(r.reward, vx - 0.05 * squared_norm, 1e-9);
    }
  }
}

TEST(HalfCheetahPier, ObservationResetAndNoTermination) {
  HalfCheetahPierEnv env;
  const Eigen::VectorXd o = env.Reset(3);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(o[i], env.Data().qpos[9 + i]);  // rootz .. ffoot.
  for (int i = 0; i < 9; ++i) EXPECT_EQ(o[8 + i], env.Data().qvel[8 + i]);
  EXPECT_FALSE(env.IsTerminal(Eigen::VectorXd::Constant(17, 1e6)));
  // rllab's reset: qpos0 + 0.01 N(0, 1) on all 17 qpos, 0.1 N(0, 1) on qvel. Standard deviations
  // of 50 x 17 draws each within 20% (about 6 standard errors).
  const testing::NoiseExtent e = testing::ResetNoiseExtent(env, 50, testing::Qpos0(env.Model()));
  EXPECT_NEAR(e.rms_qpos, 0.01, 0.002);
  EXPECT_NEAR(e.rms_qvel, 0.1, 0.02);
}

TEST(HalfCheetahPier, PushForwardGivesPositiveReward) {
  HalfCheetahPierEnv env;
  for (const double push : {3.0, -3.0}) {
    env.Reset(5);
    env.MutableData().qvel[8] = push;  // rootx.
    double sum = 0.0;
    for (int t = 0; t < 20; ++t) sum += env.Step(Eigen::VectorXd::Zero(6)).task_reward;
    EXPECT_GT(sum * push, 0.0) << push;
  }
}

TEST(HalfCheetahPier, RejectsTaskSwitching) {
  HalfCheetahPierSettings s;
  s.env.switch_clock = SwitchClock::kSimulatedTime;
  try {
    HalfCheetahPierEnv env(s);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("switch_clock"), std::string::npos) << e.what();
  }
}

// The env runs MuJoCo's position stage after every step for the centre of
// mass and starts the next step from it: the same physics as L2A's
// forward_dynamics (ctrl = action, then mj_step), bit for bit.
TEST(HalfCheetahPier, StepsAsL2AsCallSequence) {
  HalfCheetahPierEnv env;
  Eigen::VectorXd a(6);
  const int compared = testing::ExpectReplaysWithMjStep(env, 3, 300, [&a](int t) -> const Eigen::VectorXd& {
    for (int i = 0; i < 6; ++i) a[i] = 0.9 * std::sin(0.07 * t + 2.0 * i);
    return a;
  });
  EXPECT_EQ(compared, 900);
}

}  // namespace
}  // namespace m3po::envs
