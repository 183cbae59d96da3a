#include "agent/model/oracle_model.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/agent/model/recorded_episodes.h"

namespace m3po::agent {
namespace {

// Replaying the real action from every recorded step gives the real next
// observation and reward, to the bit (float rounding of the rollout's rows aside).
void ExpectReplaysTheRealSteps(Recorded& rec, OracleModel& oracle) {
  const long n = rec.d_env.NumSteps();
  const OneStepBranches b = rec.Branches();
  Eigen::MatrixXf next(n, rec.layout.obs_dim);
  Eigen::VectorXf r(n);
  oracle.BeginBranches(rec.d_env, b.starts);
  HistoryWindows windows;
  windows.Resize(rec.layout, static_cast<int>(n));
  std::mt19937_64 unused(0);
  // The float action differs from the double one by its rounding, so compare
  // with a tolerance of that size times the step's sensitivity (point-mass: linear, O(1)).
  oracle.Sample(windows, b.obs, b.act, unused, &next, &r);
  for (long i = 0; i < n; ++i) {
    EXPECT_NEAR(r(i), rec.rewards[i], 1e-5) << "step " << i;
    EXPECT_TRUE(next.row(i).isApprox(rec.next_obs[i].transpose().cast<float>(), 1e-5f)) << "step " << i;
  }
}

TEST(OracleModel, StepsFromARecordedStepAsTheRealEnvironmentDid) {
  Recorded rec(30);
  EXPECT_EQ(rec.oracle.RecordedSteps(), 60);
  EXPECT_EQ(rec.oracle.dynamics(), nullptr);
  ExpectReplaysTheRealSteps(rec, rec.oracle);
}

TEST(OracleModel, DecodedStateReplaysToTheSameSteps) {
  Recorded rec(30);
  const std::string bytes = rec.oracle.EncodeState();
  OracleModel other("point-mass");
  other.DecodeState(bytes, "test");
  EXPECT_EQ(other.RecordedSteps(), 60);
  EXPECT_EQ(other.EncodeState(), bytes);
  ExpectReplaysTheRealSteps(rec, other);
}

TEST(OracleModel, AnEndedEpisodeIsNotSteppedAgain) {
  // point-mass episodes are 200 steps: a branch from the last step ends there.
  Recorded rec(200);
  const StepIndex last{0, 199};
  rec.oracle.BeginBranches(rec.d_env, {last});
  HistoryWindows windows;
  windows.Resize(rec.layout, 1);
  Eigen::MatrixXf obs = rec.d_env.Observation(0, 199).transpose(), act = Eigen::MatrixXf::Zero(1, rec.layout.act_dim);
  Eigen::MatrixXf next(1, rec.layout.obs_dim);
  Eigen::VectorXf r(1);
  std::mt19937_64 unused(0);
  rec.oracle.Sample(windows, obs, act, unused, &next, &r);  // The episode's last step: truncated after it.
  const Eigen::MatrixXf after = next;
  rec.oracle.Sample(windows, next, act, unused, &next, &r);
  EXPECT_EQ(r(0), 0.0f);
  EXPECT_EQ(next, after);
}

TEST(OracleModel, FitChecksThatEveryStepWasRecorded) {
  Recorded rec(5);
  std::mt19937_64 rng(0);
  EXPECT_TRUE(rec.oracle.Fit(rec.d_env, {}, rng).finite);
  rec.d_env.Append(Eigen::VectorXf::Zero(rec.layout.act_dim), 0.0f, Eigen::VectorXf::Zero(rec.layout.obs_dim), false);
  EXPECT_THROW(rec.oracle.Fit(rec.d_env, {}, rng), std::logic_error);
}

}  // namespace
}  // namespace m3po::agent
