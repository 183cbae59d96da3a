#include "agent/nn/adam.h"

#include <cmath>

#include <gtest/gtest.h>

namespace m3po::agent::nn {
namespace {

using MatrixD = Matrix<double>;

TEST(Adam, FirstTwoStepsMatchHandComputation) {
  MatrixD w(1, 2), g(1, 2);
  w << 1.0, -2.0;
  ParamList<double> p = {{"w", &w, &g, false}};
  AdamSettings s;
  s.learning_rate = 0.1;
  Adam<double> adam(p, s);
  g << 0.5, -3.0;
  adam.Step();
  // Step 1: m = 0.1 g, v = 0.001 g^2; m_hat = g, v_hat = g^2 -> w -= lr g/(|g| + eps).
  EXPECT_NEAR(w(0, 0), 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  EXPECT_NEAR(w(0, 1), -2.0 + 0.1 * 3.0 / (3.0 + 1e-8), 1e-12);
  const double w0 = w(0, 0);
  g << 1.0, 0.0;
  adam.Step();
  const double m = 0.9 * 0.05 + 0.1 * 1.0, v = 0.999 * 0.00025 + 0.001 * 1.0;
  const double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
  EXPECT_NEAR(w(0, 0), w0 - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-12);
  EXPECT_EQ(adam.step_count(), 2);
}

TEST(Adam, WeightDecayIsDecoupledAndOnlyOnDecayedParameters) {
  MatrixD w = MatrixD::Constant(1, 1, 2.0), b = MatrixD::Constant(1, 1, 2.0);
  MatrixD gw = MatrixD::Zero(1, 1), gb = MatrixD::Zero(1, 1);
  AdamSettings s;
  s.learning_rate = 0.01;
  s.weight_decay = 0.5;
  Adam<double> adam({{"w", &w, &gw, true}, {"b", &b, &gb, false}}, s);
  adam.Step();
  // Zero gradient: Adam's term is 0, the decay shrinks w by (1 - lr wd).
  EXPECT_NEAR(w(0, 0), 2.0 * (1 - 0.005), 1e-15);
  EXPECT_EQ(b(0, 0), 2.0);
}

TEST(Adam, MinimisesAQuadratic) {
  MatrixD x = MatrixD::Constant(3, 1, 5.0), g(3, 1);
  MatrixD target(3, 1);
  target << 1.0, -2.0, 0.5;
  AdamSettings s;
  s.learning_rate = 0.05;
  Adam<double> adam({{"x", &x, &g, true}}, s);
  for (int i = 0; i < 2000; ++i) {
    g = 2 * (x - target);
    adam.Step();
  }
  EXPECT_LE((x - target).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Adam, ValidateNamesTheParameter) {
  AdamSettings s;
  s.beta2 = 1.0;
  try {
    s.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("beta2"), std::string::npos);
  }
}

}  // namespace
}  // namespace m3po::agent::nn
