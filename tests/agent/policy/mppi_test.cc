#include "agent/policy/mppi.h"

#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "envs/point_mass.h"

namespace m3po::agent {
namespace {

// A known answer: with no dynamics and r = -(a - 0.3)^2 on a one-step
// horizon, the weighted average moves the plan to the maximiser 0.3. The
// plan is warm-started, so repeated planning converges; 0.02 is ~ the
// sampling noise of the weighted mean after 40 rounds of 200 samples.
TEST(MppiTest, ConvergesToTheMaximiserOfAKnownReward) {
  MppiSettings s;
  s.samples = 200;
  s.horizon = 1;
  s.noise = 0.3;
  Mppi mppi(s, Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0), 1);
  const Mppi::Dynamics model = [](const Eigen::MatrixXf& obs, const Eigen::MatrixXf& a, Eigen::MatrixXf* next,
                                  Eigen::VectorXf* r) {
    *next = obs;
    *r = -(a.col(0).array() - 0.3f).square().matrix();
  };
  Eigen::MatrixXf nominal;
  mppi.ResetNominal(&nominal);
  EXPECT_EQ(nominal(0, 0), 0.0f);
  std::mt19937_64 rng(1);
  Eigen::VectorXf obs = Eigen::VectorXf::Zero(1), action;
  for (int i = 0; i < 40; ++i) mppi.Plan(obs, model, &nominal, rng, &action);
  EXPECT_NEAR(action(0), 0.3f, 0.02f);
  // Same seed, same plan.
  Eigen::MatrixXf again;
  mppi.ResetNominal(&again);
  std::mt19937_64 rng2(1);
  Eigen::VectorXf action2;
  for (int i = 0; i < 40; ++i) mppi.Plan(obs, model, &again, rng2, &action2);
  EXPECT_EQ(action, action2);
}

// MPPI alone, with the true dynamics as its model (copies of the environment
// restored to the real state before every plan: the oracle), solves
// point-mass with a fixed goal (no switch within the episode). The optimum is
// known: r = d vx - 0.05 |a|^2, and a unit of force along x adds 0.1 to vx,
// which then decays by 0.9 per step, so it is worth 0.1 sum_j 0.9^j = 1 (less
// near the end) against a marginal cost of 0.1 |a| <= 0.1: a = (d, 0) at the
// bound is optimal but for the last few steps. MPPI, which is not told d but
// plans on the true dynamics, reaches 95 % of that policy's return.
TEST(MppiTest, WithTheTrueDynamicsItSolvesPointMass) {
  const std::uint64_t seed = 5;
  envs::PointMassSettings fixed_goal;
  fixed_goal.switch_min_steps = fixed_goal.switch_max_steps = 1000000;
  envs::PointMassEnv env(fixed_goal);
  // The known optimum's return.
  double optimum = 0;
  {
    envs::PointMassEnv ref(fixed_goal);
    ref.Reset(seed);
    for (bool done = false; !done;) {
      Eigen::VectorXd a(2);
      a << ref.GoalDirection(), 0.0;
      const envs::StepResult& r = ref.Step(a);
      optimum += r.reward;
      done = r.terminated || r.truncated;
    }
  }
  MppiSettings s;
  s.samples = 64;
  s.horizon = 15;
  Mppi mppi(s, env.Spec().action_low, env.Spec().action_high, 4);
  std::vector<std::unique_ptr<envs::PointMassEnv>> copies;
  for (int i = 0; i < s.samples; ++i) copies.push_back(std::make_unique<envs::PointMassEnv>(fixed_goal));
  const Mppi::Dynamics oracle = [&](const Eigen::MatrixXf&, const Eigen::MatrixXf& a, Eigen::MatrixXf* next,
                                    Eigen::VectorXf* r) {
    for (int i = 0; i < s.samples; ++i) {
      // A copy whose episode ended (the last steps) repeats its observation with reward 0.
      if (copies[i]->StepCount() >= env.Spec().episode_steps) {
        (*r)(i) = 0;
        continue;
      }
      const envs::StepResult& res = copies[i]->Step(a.row(i).transpose().cast<double>());
      next->row(i) = res.obs.cast<float>().transpose();
      (*r)(i) = static_cast<float>(res.reward);
    }
  };
  Eigen::VectorXf obs = env.Reset(seed).cast<float>(), action;
  Eigen::MatrixXf nominal;
  mppi.ResetNominal(&nominal);
  std::mt19937_64 rng(2);
  double ret = 0;
  for (bool done = false; !done;) {
    const std::vector<std::uint8_t> state = env.SaveState();
    for (auto& c : copies) c->RestoreState(state);
    mppi.Plan(obs, oracle, &nominal, rng, &action);
    const envs::StepResult& r = env.Step(action.cast<double>());
    ret += r.reward;
    obs = r.obs.cast<float>();
    done = r.terminated || r.truncated;
  }
  std::printf("point-mass: MPPI on the true dynamics %.2f, known optimum %.2f\n", ret, optimum);
  EXPECT_GT(optimum, 200.0);
  EXPECT_GT(ret, 0.95 * optimum);
}

TEST(MppiTest, BadSettingsNameTheParameter) {
  MppiSettings s;
  s.temperature = 0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s = MppiSettings();
  s.samples = 0;
  try {
    s.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("l2a-mppi-samples"), std::string::npos);
  }
}

}  // namespace
}  // namespace m3po::agent
