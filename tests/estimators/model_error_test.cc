#include "estimators/model_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace m3po::estimators {
namespace {

// A model whose error is known by construction: mean = target + error, log_std
// fixed. The smoothed TV is then TV(N(0, s^2), N(error, sigma^2 + s^2)) per
// dimension, exact in one dimension.
struct Data {
  Eigen::MatrixXd mean, log_std, target;
};

Data Make(int rows, int dims, double error, double log_std, std::mt19937_64& gen) {
  std::normal_distribution<double> n(0.0, 1.0);
  Data d;
  d.target.resize(rows, dims);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < dims; ++j) d.target(i, j) = n(gen);
  d.mean = d.target.array() + error;
  d.log_std = Eigen::MatrixXd::Constant(rows, dims, log_std);
  return d;
}

TEST(ModelErrorTest, NllIsTheGaussianFormula) {
  Eigen::MatrixXd mean(2, 2), log_std(2, 2), target(2, 2);
  mean << 0.0, 1.0, 2.0, -1.0;
  log_std << 0.0, -1.0, 0.5, 0.0;
  target << 0.5, 1.0, 1.0, 0.0;
  std::mt19937_64 rng(1);
  const ModelErrorRows r = ComputeModelErrorRows(mean, log_std, target, ModelErrorSettings{}, rng);
  const double c = 0.5 * std::log(2 * M_PI);
  EXPECT_NEAR(0.125 + c + (-1.0) + c, r.nll(0), 1e-14);
  EXPECT_NEAR(0.5 / std::exp(1.0) + 0.5 + c + 0.5 + c, r.nll(1), 1e-14);
}

TEST(ModelErrorTest, NllOfACalibratedModelOnNoisyTargets) {
  // Targets drawn from the model itself: E[nll] = dims (0.5 log(2 pi sigma^2) + 0.5).
  std::mt19937_64 gen(2), rng(3);
  const int rows = 4000, dims = 3;
  const double sigma = 0.3;
  std::normal_distribution<double> n(0.0, sigma);
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(rows, dims), target(rows, dims);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < dims; ++j) target(i, j) = n(gen);
  const Eigen::MatrixXd log_std = Eigen::MatrixXd::Constant(rows, dims, std::log(sigma));
  ModelErrorSettings settings;
  settings.mc_samples = 2;
  const ModelErrorEstimate e = EstimateModelError(mean, log_std, target, settings, rng);
  EXPECT_NEAR(dims * (0.5 * std::log(2 * M_PI * sigma * sigma) + 0.5), e.nll.mean,
              4.0 * e.nll.std_error);
}

TEST(ModelErrorTest, OneDimensionalSmoothedTvIsExact) {
  std::mt19937_64 gen(4), rng(5);
  ModelErrorSettings settings;
  settings.resolution = 0.2;
  settings.mc_samples = 2000;
  for (double error : {0.0, 0.05, 0.3}) {
    for (double log_std : {-6.0, std::log(0.1), 0.0}) {
      const Data d = Make(20, 1, error, log_std, gen);
      const ModelErrorRows r = ComputeModelErrorRows(d.mean, d.log_std, d.target, settings, rng);
      const double sigma = std::exp(log_std);
      const double exact = TvGaussian1d(0.0, 0.2, error, std::sqrt(sigma * sigma + 0.04));
      for (int i = 0; i < 20; ++i) {
        EXPECT_NEAR(exact, r.tv_lower(i), 1e-12);
        EXPECT_NEAR(exact, r.tv_upper(i), 1e-12);
        EXPECT_NEAR(exact, r.tv(i), 4.5 * r.tv_std_error(i) + 1e-12);
      }
    }
  }
}

TEST(ModelErrorTest, DecreasesMonotonicallyAsPredictionErrorShrinks) {
  // 4 output dims, a fixed small sigma; the prediction error shrinks by halves.
  ModelErrorSettings settings;
  settings.resolution = 0.1;
  double last_mean = 2.0, last_lower = 2.0, last_upper = 2.0;
  for (double error : {0.4, 0.2, 0.1, 0.05, 0.025, 0.0}) {
    std::mt19937_64 gen(6), rng(7);
    const Data d = Make(1000, 4, error, std::log(0.02), gen);
    const ModelErrorEstimate e = EstimateModelError(d.mean, d.log_std, d.target, settings, rng);
    // Differences between consecutive steps exceed 3 standard errors of either.
    EXPECT_LT(e.tv.mean, last_mean - 3.0 * e.tv.std_error) << error;
    EXPECT_LT(e.tv_lower.mean, last_lower) << error;
    EXPECT_LT(e.tv_upper.mean, last_upper) << error;
    EXPECT_LE(e.tv_lower.mean, e.tv.mean + 4.0 * e.tv.std_error);
    EXPECT_GE(e.tv_upper.mean, e.tv.mean - 4.0 * e.tv.std_error);
    last_mean = e.tv.mean, last_lower = e.tv_lower.mean, last_upper = e.tv_upper.mean;
  }
  // A correct mean with sigma = 0.02 against s = 0.1: TV(N(0, .01), N(0, .0104))^4-ish, small.
  EXPECT_LT(last_mean, 0.05);
}

TEST(ModelErrorTest, DecreasesAsSigmaShrinksAtACorrectMean) {
  ModelErrorSettings settings;
  double last = 2.0;
  for (double log_std : {0.0, -1.0, -2.0, -3.0, -5.0}) {
    std::mt19937_64 gen(8), rng(9);
    const Data d = Make(50, 1, 0.0, log_std, gen);
    const ModelErrorRows r = ComputeModelErrorRows(d.mean, d.log_std, d.target, settings, rng);
    EXPECT_LT(r.tv_upper(0), last);
    last = r.tv_upper(0);
  }
  // sigma = e^-5 against s = 0.1: variance ratio 1 + 0.0045, TV ~ 1e-3.
  EXPECT_LT(last, 2e-3);
}

TEST(ModelErrorTest, CoarserResolutionNeverIncreasesTheTv) {
  // Data processing: a wider smoothing channel can only lower the TV (the
  // documented downward bias against the unsmoothed TV, which is 1 here).
  std::mt19937_64 gen(10);
  const Data d = Make(5, 1, 0.3, std::log(0.05), gen);
  double last = 1.0;
  for (double s : {1e-4, 0.01, 0.1, 0.3, 1.0, 3.0}) {
    ModelErrorSettings settings;
    settings.resolution = s;
    std::mt19937_64 rng(11);
    const ModelErrorRows r = ComputeModelErrorRows(d.mean, d.log_std, d.target, settings, rng);
    EXPECT_LE(r.tv_upper(0), last);
    last = r.tv_upper(0);
  }
  EXPECT_LT(last, 0.1);
}

TEST(ModelErrorTest, PerDimensionResolution) {
  std::mt19937_64 gen(12), rng(13);
  const Data d = Make(3, 2, 0.1, std::log(0.01), gen);
  ModelErrorSettings settings;
  settings.resolution_per_dim = Eigen::Vector2d(0.1, 1e6);  // second dim effectively ignored
  const ModelErrorRows r = ComputeModelErrorRows(d.mean, d.log_std, d.target, settings, rng);
  const double one_dim = TvGaussian1d(0.0, 0.1, 0.1, std::sqrt(0.01 * 0.01 + 0.01));
  EXPECT_NEAR(one_dim, r.tv_lower(0), 1e-9);
  EXPECT_NEAR(one_dim, r.tv_upper(0), 1e-6);
  settings.resolution_per_dim = Eigen::VectorXd::Constant(3, 0.1);
  EXPECT_THROW(ComputeModelErrorRows(d.mean, d.log_std, d.target, settings, rng),
               std::invalid_argument);
}

TEST(ModelErrorTest, RejectsBadSettings) {
  ModelErrorSettings s;
  s.resolution = 0.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s = ModelErrorSettings{};
  s.mc_samples = 0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s = ModelErrorSettings{};
  s.resolution_per_dim = (Eigen::VectorXd(2) << 0.1, -1.0).finished();
  try {
    s.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("resolution_per_dim[1]")) << e.what();
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2), b = Eigen::MatrixXd::Zero(2, 1);
  std::mt19937_64 rng(1);
  EXPECT_THROW(EstimateModelError(a, a, b, ModelErrorSettings{}, rng), std::invalid_argument);
}

}  // namespace
}  // namespace m3po::estimators
