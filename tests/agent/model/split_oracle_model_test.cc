#include "agent/model/split_oracle_model.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "tests/agent/model/recorded_episodes.h"

namespace m3po::agent {
namespace {

// A "learned" model whose every prediction is known: o' = 7 everywhere, r = -3;
// it counts its fits and keeps a state string, and draws once from rng per Sample.
class ConstantModel final : public RolloutModel {
 public:
  ModelFitStats Fit(const EpisodeStore&, const std::vector<long>&, std::mt19937_64&) override {
    ++fits;
    return {};
  }
  void Sample(const HistoryWindows&, const Eigen::MatrixXf& obs, const Eigen::MatrixXf&, std::mt19937_64& rng,
              Eigen::MatrixXf* next_obs, Eigen::VectorXf* rewards) override {
    rng();
    next_obs->setConstant(obs.rows(), obs.cols(), 7.0f);
    rewards->setConstant(obs.rows(), -3.0f);
  }
  DynamicsModel* dynamics() override { return nullptr; }
  std::string EncodeState() override { return state; }
  void DecodeState(const std::string& bytes, const std::string&) override { state = bytes; }

  int fits = 0;
  std::string state = "learned state";
};

// Every recorded step as a one-step branch with its real action: the true
// part must be the environment's, the other part the learned model's.
void ExpectSplit(SplitOracleModel::TruePart part) {
  auto learned = std::make_unique<ConstantModel>();
  ConstantModel* learned_view = learned.get();
  SplitOracleModel split(std::move(learned), std::make_unique<OracleModel>("point-mass"), part);
  Recorded rec(20, &split);
  const long n = rec.d_env.NumSteps();
  const OneStepBranches b = rec.Branches();
  Eigen::MatrixXf next(n, rec.layout.obs_dim);
  Eigen::VectorXf r(n);
  split.BeginBranches(rec.d_env, b.starts);
  HistoryWindows windows;
  windows.Resize(rec.layout, static_cast<int>(n));
  std::mt19937_64 rng(5), expected_rng(5);
  split.Sample(windows, b.obs, b.act, rng, &next, &r);
  expected_rng();  // Only the learned model drew.
  EXPECT_EQ(rng(), expected_rng());
  for (long i = 0; i < n; ++i) {
    if (part == SplitOracleModel::TruePart::kReward) {
      EXPECT_NEAR(r(i), rec.rewards[i], 1e-5) << "step " << i;
      EXPECT_TRUE((next.row(i).array() == 7.0f).all()) << "step " << i;
    } else {
      EXPECT_EQ(r(i), -3.0f) << "step " << i;
      EXPECT_TRUE(next.row(i).isApprox(rec.next_obs[i].transpose().cast<float>(), 1e-5f)) << "step " << i;
    }
  }
  std::mt19937_64 fit_rng(0);
  split.Fit(rec.d_env, {}, fit_rng);
  EXPECT_EQ(learned_view->fits, 1);
}

TEST(SplitOracleModel, TrueRewardsWithTheLearnedNextObservations) { ExpectSplit(SplitOracleModel::TruePart::kReward); }

TEST(SplitOracleModel, TrueNextObservationsWithTheLearnedRewards) {
  ExpectSplit(SplitOracleModel::TruePart::kNextObs);
}

TEST(SplitOracleModel, StateRoundTripsBothHalves) {
  auto make = [](std::string learned_state) {
    auto learned = std::make_unique<ConstantModel>();
    learned->state = std::move(learned_state);
    return std::make_unique<SplitOracleModel>(std::move(learned), std::make_unique<OracleModel>("point-mass"),
                                              SplitOracleModel::TruePart::kReward);
  };
  auto a = make("weights of a");
  Recorded rec(10, a.get());
  const std::string bytes = a->EncodeState();
  auto b = make("other");
  b->DecodeState(bytes, "test");
  EXPECT_EQ(b->EncodeState(), bytes);
  EXPECT_THROW(b->DecodeState(bytes.substr(0, bytes.size() / 2), "test"), std::runtime_error);
}

}  // namespace
}  // namespace m3po::agent
