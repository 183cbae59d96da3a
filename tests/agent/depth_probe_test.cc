#include "agent/depth_probe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace m3po::agent {
namespace {

WindowLayout Layout() { return {2, 1, 4}; }  // |O| = 2, |A| = 1, H = 4.

// Real system: o' = o + (a, 0), r = 0. The model predicts delta o = (a + bias, 0)
// and r = 0 with std 1e-4, so after j open-loop steps its o_{t+j} - o_t is
// off by j * bias in the first dimension and exact elsewhere.
class BiasedModel : public DynamicsModel {
 public:
  explicit BiasedModel(float bias) : layout_(Layout()), bias_(bias) {}
  const WindowLayout& layout() const override { return layout_; }
  int ensemble_size() const override { return 2; }
  const std::vector<int>& elites() const override { return elites_; }
  ModelTrainReport Train(const TransitionBatch&, std::mt19937_64&) override { throw std::logic_error("unused"); }
  void Predict(const HistoryWindows&, const Eigen::Ref<const Eigen::MatrixXf>&, const Eigen::Ref<const Eigen::MatrixXf>&,
               std::mt19937_64&, ModelPrediction*) override {
    throw std::logic_error("unused");
  }
  void PredictMember(int member, const HistoryWindows& windows, const Eigen::Ref<const Eigen::MatrixXf>& obs,
                     const Eigen::Ref<const Eigen::MatrixXf>& action, Eigen::MatrixXf* mean,
                     Eigen::MatrixXf* log_std) override {
    EXPECT_TRUE(member == 0 || member == 1);
    EXPECT_EQ(windows.rows(), obs.rows());
    mean->setZero(obs.rows(), 3);
    mean->col(1) = action.col(0).array() + bias_;
    log_std->setConstant(obs.rows(), 3, std::log(1e-4f));
  }
  ModelScores Evaluate(const TransitionBatch&) override { throw std::logic_error("unused"); }
  std::string EncodeState() override { return {}; }
  void DecodeState(const std::string&, const std::string&) override {}
  void Save(const std::string&) override {}
  void Load(const std::string&) override {}

 private:
  WindowLayout layout_;
  float bias_;
  std::vector<int> elites_ = {1, 0};
};

EpisodeStore RandomWalks(int episodes, int length, std::mt19937_64& rng) {
  EpisodeStore d(Layout());
  std::normal_distribution<float> g(0.f, 1.f);
  for (int e = 0; e < episodes; ++e) {
    Eigen::VectorXf o = Eigen::VectorXf::Zero(2);
    d.BeginEpisode(o);
    for (int t = 0; t < length; ++t) {
      Eigen::VectorXf a(1);
      a(0) = g(rng);
      o(0) += a(0);
      d.Append(a, 0.f, o, false);
    }
  }
  return d;
}

// The smoothed TV of estimators/model_error.h for an error b in one dimension
// and none elsewhere, sigma -> 0: TV(N(0, s^2), N(b, s^2)) = 2 Phi(|b| / 2s) - 1.
double ShiftTv(double b, double s) { return std::erf(std::abs(b) / (2 * s) / std::sqrt(2.0)); }

TEST(DepthProbe, ErrorGrowsWithDepthAsTheBiasCompounds) {
  std::mt19937_64 rng(1);
  const EpisodeStore d = RandomWalks(4, 30, rng);
  BiasedModel model(0.02f);
  DepthProbeSettings probe;
  probe.starts = 400;
  probe.k_max = 6;
  estimators::ModelErrorSettings error;  // resolution 0.1
  const auto by_depth = ProbeErrorByDepth(d, 0, model, probe, error, rng);
  ASSERT_EQ(by_depth.size(), 6u);
  for (int j = 1; j <= 6; ++j) {
    const auto& e = by_depth[j - 1];
    EXPECT_NEAR(e.tv.mean, ShiftTv(0.02 * j, 0.1), 4 * e.tv.std_error + 1e-3) << "depth " << j;
  }
}

TEST(DepthProbe, ExactModelHasNearZeroErrorAtEveryDepth) {
  std::mt19937_64 rng(2);
  const EpisodeStore d = RandomWalks(3, 20, rng);
  BiasedModel model(0.0f);
  DepthProbeSettings probe;
  probe.k_max = 5;
  const auto by_depth = ProbeErrorByDepth(d, 0, model, probe, estimators::ModelErrorSettings{}, rng);
  ASSERT_EQ(by_depth.size(), 5u);
  for (const auto& e : by_depth) EXPECT_LT(e.tv.mean, 0.01);
}

TEST(DepthProbe, StartsNeedKMaxRealStepsAfterThemAndComeFromFirstStepOn) {
  std::mt19937_64 rng(3);
  const EpisodeStore d = RandomWalks(2, 10, rng);  // steps 0..19, episode 1 = steps 10..19
  BiasedModel model(0.0f);
  DepthProbeSettings probe;
  probe.k_max = 11;  // longer than any episode
  EXPECT_TRUE(ProbeErrorByDepth(d, 0, model, probe, estimators::ModelErrorSettings{}, rng).empty());
  probe.k_max = 10;  // only t = 0 of an episode qualifies; from step 12 on, none
  EXPECT_EQ(ProbeErrorByDepth(d, 0, model, probe, estimators::ModelErrorSettings{}, rng).size(), 10u);
  EXPECT_TRUE(ProbeErrorByDepth(d, 12, model, probe, estimators::ModelErrorSettings{}, rng).empty());
  probe.starts = 1;
  EXPECT_THROW(ProbeErrorByDepth(d, 0, model, probe, estimators::ModelErrorSettings{}, rng), std::invalid_argument);
}

}  // namespace
}  // namespace m3po::agent
