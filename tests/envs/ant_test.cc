// The ant both ant envs run on = Gym's ant.xml. The reference numbers below are
// Gym's, written here by hand; masses are derived from the geom sizes.
#include "envs/ant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "envs/ant_fwd_bwd.h"
#include "tests/envs/test_util.h"

namespace m3po::envs {
namespace {

using testing::CapsuleVolume;

constexpr double kDeg = M_PI / 180.0;

TEST(Ant, ModelConstantsAreGyms) {
  ModelPtr model = LoadModelFile("ant.xml");
  const mjModel& m = *model;
  EXPECT_EQ(m.opt.integrator, mjINT_RK4);
  EXPECT_EQ(m.opt.timestep, 0.01);
  ASSERT_EQ(m.nq, 15);
  ASSERT_EQ(m.nv, 14);
  ASSERT_EQ(m.nu, 8);
  // Density 5: the torso sphere (r 0.25), per leg an aux and a thigh capsule of
  // length |(0.2, 0.2)| and a shin of |(0.4, 0.4)|, all r 0.08.
  const double r = 0.08, aux = std::hypot(0.2, 0.2) / 2, shin = std::hypot(0.4, 0.4) / 2;
  const int torso = mj_name2id(&m, mjOBJ_BODY, "torso");
  ASSERT_GE(torso, 0);
  EXPECT_NEAR(m.body_mass[torso], 5.0 * testing::SphereVolume(0.25), 1e-12);
  EXPECT_NEAR(m.body_mass[torso], 0.32725, 1e-5);  // By hand.
  double total = 0.0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 5.0 * (testing::SphereVolume(0.25) + 4 * (2 * CapsuleVolume(r, aux) + CapsuleVolume(r, shin))),
              1e-12);
  EXPECT_NEAR(total, 0.91088, 1e-5);

  // Gym's actuator order, which L2A's crippled-leg indices assume: hip_4, ankle_4, hip_1, ankle_1, ...
  const std::vector<std::string> order = {"hip_4", "ankle_4", "hip_1", "ankle_1",
                                          "hip_2", "ankle_2", "hip_3", "ankle_3"};
  // Ankle ranges: legs 1 and 4 bend one way, 2 and 3 the other.
  const double ankle_lo[5] = {0, 30, -70, -70, 30};
  for (int a = 0; a < 8; ++a) {
    SCOPED_TRACE(order[a]);
    const int j = mj_name2id(&m, mjOBJ_JOINT, order[a].c_str());
    ASSERT_GE(j, 0);
    EXPECT_EQ(m.actuator_trnid[2 * a], j);
    EXPECT_EQ(m.actuator_gear[6 * a], 150.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a], -1.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a + 1], 1.0);
    EXPECT_EQ(m.dof_armature[m.jnt_dofadr[j]], 1.0);
    EXPECT_EQ(m.dof_damping[m.jnt_dofadr[j]], 1.0);
    const int leg = order[a].back() - '0';
    const double lo = order[a][0] == 'h' ? -30 : ankle_lo[leg];
    EXPECT_NEAR(m.jnt_range[2 * j], lo * kDeg, 1e-15);
    EXPECT_NEAR(m.jnt_range[2 * j + 1], (lo + (order[a][0] == 'h' ? 60 : 40)) * kDeg, 1e-15);
  }
  for (int g = 0; g < m.ngeom; ++g) {
    EXPECT_EQ(m.geom_friction[3 * g], 1.0);
    EXPECT_EQ(m.geom_condim[g], 3);
    EXPECT_EQ(m.geom_margin[g], 0.01);
  }
  // rllab-style envs (L2A's) start from this numeric; Gym's and PEARL's from qpos0 (torso 0.75 m up).
  const int init = mj_name2id(&m, mjOBJ_NUMERIC, "init_qpos");
  ASSERT_GE(init, 0);
  const double init_qpos[15] = {0, 0, 0.55, 1, 0, 0, 0, 0, 1, 0, -1, 0, -1, 0, 1};
  for (int i = 0; i < 15; ++i) EXPECT_EQ(m.numeric_data[m.numeric_adr[init] + i], init_qpos[i]) << i;
  EXPECT_EQ(m.qpos0[2], 0.75);
}

TEST(Ant, ObservationIsQposWithoutXYThenQvel) {
  AntFwdBwdEnv env;
  const Eigen::VectorXd o = env.Reset(1);
  ASSERT_EQ(o.size(), 27);
  for (int i = 0; i < 13; ++i) EXPECT_EQ(o[i], env.Data().qpos[i + 2]);
  for (int i = 0; i < 14; ++i) EXPECT_EQ(o[13 + i], env.Data().qvel[i]);
  testing::ExpectSimulation(env, mjINT_RK4, 0.01, 5, 0.05, 1000);
}

}  // namespace
}  // namespace m3po::envs
