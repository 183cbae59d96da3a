// Helpers shared by the per-environment tests.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "envs/env.h"
#include "envs/mujoco_env.h"
#include "envs/mujoco_support.h"

namespace m3po::envs::testing {

// The first seed in [0, 1000) whose Reset gives a task for which pred holds.
template <typename E, typename Pred>
uint64_t SeedWhere(E& env, Pred pred) {
  for (uint64_t s = 0; s < 1000; ++s) {
    env.Reset(s);
    if (pred(env)) return s;
  }
  return 1000;
}

// Steps with zero actions for up to n steps and returns the gaps (in steps)
// between consecutive task switches, counting the first from the reset.
inline std::vector<int> SwitchGaps(Env& env, uint64_t seed, int n) {
  env.Reset(seed);
  std::vector<int> gaps;
  int last = 0;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env.Spec().act_dim);
  for (int t = 1; t <= n; ++t) {
    const StepResult& r = env.Step(zero);
    if (r.task.switched) {
      gaps.push_back(t - last);
      last = t;
    }
    if (r.terminated || r.truncated) break;
  }
  return gaps;
}

// Checks the simulation constants a reference task fixes: integrator,
// timestep, frame skip (and so dt) and episode length.
inline void ExpectSimulation(const MujocoEnv& env, int integrator, double timestep, int frame_skip, double dt,
                             int episode_steps) {
  EXPECT_EQ(env.Model().opt.integrator, integrator);
  EXPECT_EQ(env.Model().opt.timestep, timestep);
  EXPECT_EQ(env.Spec().frame_skip, frame_skip);
  EXPECT_DOUBLE_EQ(env.Spec().dt, dt);  // timestep * frame_skip, rounded.
  EXPECT_EQ(env.Spec().episode_steps, episode_steps);
}

// MuJoCo's capsule volume (m^3), which inertiafromgeom multiplies by the
// density: a cylinder of length 2 * half_length plus a sphere of the radius.
inline double CapsuleVolume(double radius, double half_length) {
  return M_PI * radius * radius * 2.0 * half_length + 4.0 / 3.0 * M_PI * radius * radius * radius;
}

inline double SphereVolume(double radius) { return 4.0 / 3.0 * M_PI * radius * radius * radius; }

// The centre of mass of body's subtree at the positions qpos, summed here
// from body masses and mj_kinematics' xipos (independently of mj_comPos):
// the references' mass_center / get_body_com / com_subtree.
inline Eigen::Vector3d SubtreeCom(const mjModel& m, const Eigen::VectorXd& qpos, int body) {
  DataPtr d = MakeData(&m);
  for (int i = 0; i < m.nq; ++i) d->qpos[i] = qpos[i];
  mj_kinematics(&m, d.get());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (int b = 0; b < m.nbody; ++b) {
    int a = b;
    while (a != body && a != 0) a = m.body_parentid[a];
    if (a != body) continue;
    sum += m.body_mass[b] * Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b);
    mass += m.body_mass[b];
  }
  return sum / mass;
}

// Replays env with raw MuJoCo the way the Python references step (mj_step
// frame_skip times after writing ctrl) on a copy of env's model, re-copied
// whenever the task switched, from the reset state (qpos, qvel and the
// qacc_warmstart that the reset's mj_forward left; a second mj_forward would
// renormalise a free joint's quaternion once more): qpos and qvel must stay
// bit-identical. action(t) is the action of step t. Returns the number of
// steps compared.
template <typename Action>
int ExpectReplaysWithMjStep(MujocoEnv& env, int seeds, int steps, Action action) {
  int compared = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    env.Reset(static_cast<uint64_t>(seed));
    ModelPtr m(mj_copyModel(nullptr, &env.Model()));
    DataPtr d = MakeData(m.get());
    std::copy(env.Data().qpos, env.Data().qpos + m->nq, d->qpos);
    std::copy(env.Data().qvel, env.Data().qvel + m->nv, d->qvel);
    std::copy(env.Data().qacc_warmstart, env.Data().qacc_warmstart + m->nv, d->qacc_warmstart);
    for (int t = 0; t < steps; ++t, ++compared) {
      const StepResult& r = env.Step(action(t));
      if (r.task.switched) mj_copyModel(m.get(), &env.Model());
      std::copy(env.Data().ctrl, env.Data().ctrl + m->nu, d->ctrl);  // The env's, masks included.
      for (int k = 0; k < env.Spec().frame_skip; ++k) mj_step(m.get(), d.get());
      for (int i = 0; i < m->nq; ++i) EXPECT_EQ(env.Data().qpos[i], d->qpos[i]) << "seed " << seed << " step " << t;
      for (int i = 0; i < m->nv; ++i) EXPECT_EQ(env.Data().qvel[i], d->qvel[i]) << "seed " << seed << " step " << t;
      if (::testing::Test::HasFailure() || r.terminated || r.truncated) break;
    }
  }
  return compared;
}

// Reset noise over `seeds` resets: the largest and the root-mean-square
// departure of qpos from init and of qvel from 0. Free and ball joints'
// quaternions are left out: mj_forward at reset (as Gym's set_state) renormalises them.
struct NoiseExtent {
  double max_qpos = 0.0, max_qvel = 0.0, rms_qpos = 0.0, rms_qvel = 0.0;
};
inline NoiseExtent ResetNoiseExtent(MujocoEnv& env, int seeds, const Eigen::VectorXd& init) {
  const mjModel& m = env.Model();
  std::vector<bool> quaternion(m.nq, false);
  for (int j = 0; j < m.njnt; ++j) {
    const int adr = m.jnt_qposadr[j];
    if (m.jnt_type[j] == mjJNT_FREE) std::fill(quaternion.begin() + adr + 3, quaternion.begin() + adr + 7, true);
    if (m.jnt_type[j] == mjJNT_BALL) std::fill(quaternion.begin() + adr, quaternion.begin() + adr + 4, true);
  }
  NoiseExtent e;
  int nq = 0, nv = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    env.Reset(static_cast<uint64_t>(seed));
    for (int i = 0; i < m.nq; ++i) {
      if (quaternion[i]) continue;
      const double x = env.Data().qpos[i] - init[i];
      e.max_qpos = std::max(e.max_qpos, std::abs(x));
      e.rms_qpos += x * x;
      ++nq;
    }
    for (int i = 0; i < m.nv; ++i, ++nv) {
      e.max_qvel = std::max(e.max_qvel, std::abs(env.Data().qvel[i]));
      e.rms_qvel += env.Data().qvel[i] * env.Data().qvel[i];
    }
  }
  e.rms_qpos = std::sqrt(e.rms_qpos / nq);
  e.rms_qvel = std::sqrt(e.rms_qvel / nv);
  return e;
}
inline Eigen::VectorXd Qpos0(const mjModel& m) { return Eigen::Map<const Eigen::VectorXd>(m.qpos0, m.nq); }

// Gym's U(-scale, scale) on qpos (around qpos0) and on qvel: every draw inside,
// and the largest of the many near the bound (within 10%): a Gaussian of that
// scale would leave it, one a tenth as wide would not come near.
inline void ExpectUniformResetNoise(MujocoEnv& env, int seeds, double scale) {
  const NoiseExtent e = ResetNoiseExtent(env, seeds, Qpos0(env.Model()));
  EXPECT_LE(e.max_qpos, scale);
  EXPECT_LE(e.max_qvel, scale);
  EXPECT_GT(e.max_qpos, 0.9 * scale);
  EXPECT_GT(e.max_qvel, 0.9 * scale);
}

// IsTerminal of base with obs[index] = value, against terminal, for each row.
struct TerminalCase {
  int index;
  double value;
  bool terminal;
};
inline void ExpectTerminal(const Env& env, const Eigen::VectorXd& base, const std::vector<TerminalCase>& cases) {
  for (const TerminalCase& c : cases) {
    Eigen::VectorXd obs = base;
    obs[c.index] = c.value;
    EXPECT_EQ(env.IsTerminal(obs), c.terminal) << "obs[" << c.index << "] = " << c.value;
  }
}

// One body made of one capsule at density 1000 (Gym's hopper and walker): its
// mass derived from the capsule (and computed on paper, docs/envs.md) and its friction.
struct CapsuleBody {
  const char* body;
  double radius, half_length, by_hand, friction;
};
inline void ExpectCapsuleBodies(const mjModel& m, const std::vector<CapsuleBody>& bodies) {
  for (const CapsuleBody& p : bodies) {
    SCOPED_TRACE(p.body);
    const int b = mj_name2id(&m, mjOBJ_BODY, p.body);
    ASSERT_GE(b, 0);
    // MuJoCo's arithmetic of the same formula: equal up to rounding.
    EXPECT_NEAR(m.body_mass[b], 1000.0 * CapsuleVolume(p.radius, p.half_length), 1e-12);
    EXPECT_NEAR(m.body_mass[b], p.by_hand, 1e-4);
    ASSERT_EQ(m.body_geomnum[b], 1);
    EXPECT_EQ(m.geom_friction[3 * m.body_geomadr[b]], p.friction);
  }
}

inline Eigen::VectorXd QposOf(const MujocoEnv& env) {
  return Eigen::Map<const Eigen::VectorXd>(env.Data().qpos, env.Model().nq);
}

// One limb of Gym's half-cheetah (half_cheetah.xml; L2A's blocks file has the
// same): its body, capsule half-length, hinge and actuator.
struct CheetahLimb {
  const char* name;  // Body, joint and actuator share it.
  double half_length;
  double range_lo, range_hi;  // rad
  double stiffness, damping, gear;
};

inline const std::vector<CheetahLimb>& GymCheetahLimbs() {
  static const std::vector<CheetahLimb> kLimbs = {
      {"bthigh", 0.145, -0.52, 1.05, 240, 6, 120}, {"bshin", 0.15, -0.785, 0.785, 180, 4.5, 90},
      {"bfoot", 0.094, -0.4, 0.785, 120, 3, 60},   {"fthigh", 0.133, -1.0, 0.7, 180, 4.5, 120},
      {"fshin", 0.106, -1.2, 0.87, 120, 3, 60},    {"ffoot", 0.07, -0.5, 0.5, 60, 1.5, 30},
  };
  return kLimbs;
}
inline constexpr double kCheetahRadius = 0.046;  // Every capsule of the cheetah.

// The cheetah's capsule volume: torso (x = -0.5 to 0.5, half-length 0.5), head (0.15) and the limbs.
inline double CheetahVolume() {
  double v = CapsuleVolume(kCheetahRadius, 0.5) + CapsuleVolume(kCheetahRadius, 0.15);
  for (const CheetahLimb& l : GymCheetahLimbs()) v += CapsuleVolume(kCheetahRadius, l.half_length);
  return v;
}

// Checks the cheetah's limbs against Gym's numbers, masses = density * volume.
inline void ExpectGymCheetahLimbs(const mjModel& m, double density) {
  for (const CheetahLimb& l : GymCheetahLimbs()) {
    SCOPED_TRACE(l.name);
    const int body = mj_name2id(&m, mjOBJ_BODY, l.name);
    const int joint = mj_name2id(&m, mjOBJ_JOINT, l.name);
    const int act = mj_name2id(&m, mjOBJ_ACTUATOR, l.name);
    ASSERT_GE(body, 0);
    ASSERT_GE(joint, 0);
    ASSERT_GE(act, 0);
    // MuJoCo's arithmetic of the same formula: equal up to rounding.
    EXPECT_NEAR(m.body_mass[body], density * CapsuleVolume(kCheetahRadius, l.half_length), 1e-12);
    EXPECT_TRUE(m.jnt_limited[joint]);
    EXPECT_EQ(m.jnt_range[2 * joint], l.range_lo);
    EXPECT_EQ(m.jnt_range[2 * joint + 1], l.range_hi);
    EXPECT_EQ(m.jnt_stiffness[joint], l.stiffness);
    EXPECT_EQ(m.dof_damping[m.jnt_dofadr[joint]], l.damping);
    EXPECT_EQ(m.dof_armature[m.jnt_dofadr[joint]], 0.1);
    EXPECT_EQ(m.actuator_gear[6 * act], l.gear);
    EXPECT_EQ(m.actuator_trnid[2 * act], joint);
    EXPECT_EQ(m.actuator_ctrlrange[2 * act], -1.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * act + 1], 1.0);
  }
}

}  // namespace m3po::envs::testing
