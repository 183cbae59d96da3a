#include "bounds/trivial_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bounds/choose_k.h"

namespace m3po::bounds {
namespace {

TEST(TrivialBoundTest, IsTwoRMaxPlusEpsROverOneMinusGamma) {
  EXPECT_NEAR(TrivialBound(0.9, 1.0, 0.0), 20.0, 20.0 * 1e-14);
  EXPECT_NEAR(TrivialBound(0.99, 3.0, 0.5), 650.0, 650.0 * 1e-14);  // (6 + 0.5) / 0.01, 1 - 0.99 rounded
  BoundInputs in;
  in.gamma = 0.9;
  in.r_max = 2.0;
  in.eps_r = 1.0;
  EXPECT_NEAR(TrivialBound(Theorem::kT3, in), 40.0, 40.0 * 1e-14);  // Theorem 3 reads no eps_r.
  EXPECT_NEAR(TrivialBound(Theorem::kT7, in), 50.0, 50.0 * 1e-14);
  DepthAwareInputs d;
  d.gamma = 0.5;
  d.r_max = 1.0;
  d.eps_r = 0.5;
  EXPECT_DOUBLE_EQ(TrivialBound(d), 5.0);
  EXPECT_THROW(TrivialBound(1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(TrivialBound(0.9, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(TrivialBound(0.9, 1.0, -1.0), std::invalid_argument);
}

TEST(TrivialBoundTest, VacuousAtOrAboveItAndForNonFiniteValues) {
  EXPECT_TRUE(IsVacuous(20.0, 20.0));
  EXPECT_TRUE(IsVacuous(20.0 * (1 - 1e-12), 20.0));  // a capped series summed to its tolerance
  EXPECT_TRUE(IsVacuous(67.391, 20.0));
  EXPECT_FALSE(IsVacuous(19.99, 20.0));
  EXPECT_TRUE(IsVacuous(std::numeric_limits<double>::infinity(), 20.0));
  EXPECT_TRUE(IsVacuous(std::numeric_limits<double>::quiet_NaN(), 20.0));
}

// The tight form caps every per-step L1 bound at 2, so with eps_pi = 1 it is
// the trivial bound exactly (vacuous); with small errors it is far below.
TEST(TrivialBoundTest, ChooseKFlagsTheTightFormAtItsCapAndNotBelow) {
  BoundInputs in;
  in.gamma = 0.9;
  in.eps_pi = 1.0;
  in.eps_m_prime = 1.0;
  KChoice c = ChooseK(Theorem::kT3, Form::kTight, in, 10);
  EXPECT_NEAR(c.trivial, 20.0, 20.0 * 1e-14);
  EXPECT_NEAR(c.discrepancy, 20.0, 20.0 * 1e-9);
  EXPECT_TRUE(c.vacuous);
  in.eps_m_prime = 0.999;
  c = ChooseK(Theorem::kT3, Form::kTight, in, 10);
  EXPECT_NEAR(c.discrepancy, 20.0 - 0.9 * 0.002, 1e-9);  // gamma (2 - 2 eps_m') below at t = 1
  EXPECT_FALSE(c.vacuous);
  in.eps_pi = 0.01;
  in.eps_m_prime = 0.005;
  c = ChooseK(Theorem::kT3, Form::kTight, in, 10);
  EXPECT_LT(c.discrepancy, 10.0);
  EXPECT_FALSE(c.vacuous);
  // The published form can exceed it: 67.39 at these inputs (docs/theory.md's Eq. 18 example).
  in.eps_pi = 0.2;
  in.eps_m_prime = 0.05;
  c = ChooseK(Theorem::kT3, Form::kPublished, in, 1);
  EXPECT_GT(c.discrepancy, 20.0);
  EXPECT_TRUE(c.vacuous);
  // Depth-aware: E_j = 1 at every depth and eps_pi = 1 caps every step.
  DepthAwareInputs d;
  d.gamma = 0.9;
  d.eps_pi = 1.0;
  d.eps_m_prime_by_depth.assign(5, 1.0);
  d.kind = DepthErrorKind::kCumulative;
  const KChoice dc = ChooseKDepthAware(Form::kTight, d, 5);
  EXPECT_TRUE(dc.vacuous);
  d.eps_pi = 0.01;
  d.eps_m_prime_by_depth.assign(5, 0.01);
  EXPECT_FALSE(ChooseKDepthAware(Form::kTight, d, 5).vacuous);
}

}  // namespace
}  // namespace m3po::bounds
