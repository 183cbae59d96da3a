#include "agent/nn/mlp.h"

#include <random>

#include <gtest/gtest.h>

#include "tests/agent/nn/grad_check.h"

namespace m3po::agent::nn {
namespace {

using testing::MatrixD;

TEST(Mlp, ForwardEqualsHandComposedLayers) {
  std::mt19937_64 rng(10);
  Mlp<double> mlp({3, {4, 5}, 2, ActivationKind::kTanh}, rng);
  const MatrixD x = testing::RandomMatrix(4, 3, rng);
  const auto& l = mlp.layers();
  MatrixD h = ((x * l[0].weight()).rowwise() + l[0].bias().row(0)).array().tanh();
  h = ((h * l[1].weight()).rowwise() + l[1].bias().row(0)).array().tanh();
  const MatrixD y = (h * l[2].weight()).rowwise() + l[2].bias().row(0);
  EXPECT_TRUE(mlp.Forward(x).isApprox(y, 1e-14));
}

TEST(Mlp, InferEqualsForwardForEveryActivationAndBatchSize) {
  for (auto kind : {ActivationKind::kSwish, ActivationKind::kRelu, ActivationKind::kTanh, ActivationKind::kSigmoid,
                    ActivationKind::kIdentity}) {
    std::mt19937_64 rng(12);
    Mlp<double> mlp({3, {6, 5}, 2, kind}, rng);
    MlpWorkspace<double> ws;
    for (int n : {1, 7, 1, 3}) {  // batch size changes resize the workspace
      const MatrixD x = testing::RandomMatrix(n, 3, rng);
      const MatrixD y = mlp.Forward(x);
      EXPECT_TRUE(mlp.Infer(x, &ws).isApprox(y, 1e-14)) << ActivationName(kind) << " n=" << n;
    }
  }
  std::mt19937_64 rng(13);
  Mlp<double> single({3, {}, 2}, rng);
  MlpWorkspace<double> ws;
  const MatrixD x = testing::RandomMatrix(2, 3, rng);
  EXPECT_TRUE(single.Infer(x, &ws).isApprox(single.Forward(x), 1e-14));
  EXPECT_THROW(single.Infer(MatrixD::Zero(2, 4), &ws), std::invalid_argument);
}

TEST(Mlp, BackwardInputEqualsBackwardsDxAndLeavesParameterGradientsAlone) {
  for (const std::vector<int>& hidden : {std::vector<int>{}, std::vector<int>{6, 5}}) {
    std::mt19937_64 rng(14);
    Mlp<double> mlp({3, hidden, 2, ActivationKind::kSwish}, rng);
    const MatrixD x = testing::RandomMatrix(4, 3, rng), c = testing::RandomMatrix(4, 2, rng);
    mlp.ZeroGrad();
    mlp.Forward(x);
    const MatrixD dx = mlp.Backward(c);
    mlp.ZeroGrad();
    mlp.Forward(x);
    EXPECT_TRUE(mlp.BackwardInput(c).isApprox(dx, 1e-15));
    for (const auto& p : mlp.Parameters()) EXPECT_EQ(p.grad->cwiseAbs().maxCoeff(), 0.0) << p.name;
  }
}

TEST(Mlp, GradientsMatchFiniteDifferencesForEveryActivation) {
  for (auto kind : {ActivationKind::kSwish, ActivationKind::kRelu, ActivationKind::kTanh}) {
    std::mt19937_64 rng(11);
    Mlp<double> mlp({3, {6, 5}, 2, kind}, rng);
    MatrixD x = testing::RandomMatrix(7, 3, rng);
    const MatrixD c = testing::RandomMatrix(7, 2, rng);
    const ParamList<double> params = mlp.Parameters("mlp/");
    ASSERT_EQ(params.size(), 6u);
    auto forward = [&] { return mlp.Forward(x).cwiseProduct(c).sum(); };
    auto fb = [&] {
      mlp.ZeroGrad();
      const double l = forward();
      mlp.Backward(c);
      return l;
    };
    testing::ExpectParamGradientsMatch(params, fb, forward);
    fb();
    const MatrixD dx = mlp.Backward(c);
    EXPECT_LE(testing::MaxRelativeError(forward, &x, dx), 1e-4) << ActivationName(kind);
  }
}

TEST(Mlp, BackwardParamsOnlyGivesTheSameParameterGradients) {
  std::mt19937_64 rng(12);
  Mlp<double> mlp({2, {3}, 2, ActivationKind::kSwish}, rng);
  const MatrixD x = testing::RandomMatrix(5, 2, rng), c = testing::RandomMatrix(5, 2, rng);
  mlp.Forward(x);
  mlp.Backward(c);
  const MatrixD g = mlp.layers()[0].weight_grad();
  mlp.ZeroGrad();
  mlp.Forward(x);
  mlp.BackwardParamsOnly(c);
  EXPECT_TRUE(mlp.layers()[0].weight_grad().isApprox(g, 1e-15));
}

TEST(Mlp, NoHiddenLayersIsOneLinear) {
  std::mt19937_64 rng(13);
  Mlp<double> mlp({3, {}, 2, ActivationKind::kSwish}, rng);
  EXPECT_EQ(mlp.layers().size(), 1u);
  MatrixD x = testing::RandomMatrix(2, 3, rng);
  const MatrixD c = testing::RandomMatrix(2, 2, rng);
  auto forward = [&] { return mlp.Forward(x).cwiseProduct(c).sum(); };
  forward();
  const MatrixD dx = mlp.Backward(c);
  EXPECT_LE(testing::MaxRelativeError(forward, &x, dx), 1e-4);
}

TEST(Mlp, SettingsValidateNamesTheParameter) {
  MlpSettings s{3, {4, 0}, 2};
  try {
    s.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hidden[1]"), std::string::npos);
  }
}

}  // namespace
}  // namespace m3po::agent::nn
