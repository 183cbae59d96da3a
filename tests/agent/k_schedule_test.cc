#include "agent/k_schedule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "bounds/depth_aware.h"

namespace m3po::agent {
namespace {

TEST(KScheduleTest, FixedGivesKEveryEpoch) {
  const KSchedule s = KSchedule::Parse("fixed:5");
  for (int e : {0, 1, 50, 1000}) {
    EXPECT_EQ(s.At(e).k, 5);
    EXPECT_EQ(s.At(e).model_weight, 1.0);
  }
  EXPECT_EQ(s.MaxK(), 5);
}

TEST(KScheduleTest, LinearIsTable1ThresholdedLine) {
  // Table 1: 1 -> 25 over epochs 20 -> 100: f(e) = min(max(1 + (e-20)/80 * 24, 1), 25).
  const KSchedule s = KSchedule::Parse("linear:1,25,20,100");
  EXPECT_EQ(s.At(0).k, 1);
  EXPECT_EQ(s.At(20).k, 1);
  EXPECT_EQ(s.At(30).k, 4);   // 1 + 10/80 * 24 = 4.
  EXPECT_EQ(s.At(60).k, 13);  // 1 + 0.5 * 24.
  EXPECT_EQ(s.At(99).k, 24);  // 24.7, floored as MBPO's int().
  EXPECT_EQ(s.At(100).k, 25);
  EXPECT_EQ(s.At(500).k, 25);
  EXPECT_EQ(s.MaxK(), 25);
  for (int e = 1; e < 200; ++e) EXPECT_GE(s.At(e).k, s.At(e - 1).k);
}

TEST(KScheduleTest, M3poHDecaysModelWeightFromOneToZero) {
  // A.16 / Table 3, e.g. Walker2D: 50 -> 100.
  const KSchedule s = KSchedule::Parse("m3po-h:50,100");
  EXPECT_EQ(s.At(0).model_weight, 1.0);
  EXPECT_EQ(s.At(50).model_weight, 1.0);
  EXPECT_DOUBLE_EQ(s.At(75).model_weight, 0.5);
  EXPECT_DOUBLE_EQ(s.At(90).model_weight, 0.2);
  EXPECT_EQ(s.At(100).model_weight, 0.0);
  EXPECT_EQ(s.At(300).model_weight, 0.0);
  for (int e : {0, 75, 300}) EXPECT_EQ(s.At(e).k, 1);
}

TEST(KScheduleTest, BoundPicksOneWhenModelErrorExceedsPolicyShift) {
  const KSchedule s = KSchedule::Parse("bound:theorem=3,form=published,kmax=20");
  Estimates est;
  const double gamma = 0.9;
  est.eps_m_prime = 0.3;
  est.eps_pi = 0.1;
  EXPECT_EQ(s.At(0, &est, gamma).k, 1);
  est.eps_m_prime = 0.01;  // Model better than the policy shift: longer branches.
  est.eps_pi = 0.3;
  EXPECT_GT(s.At(0, &est, gamma).k, 1);
}

// Per-depth errors that are small for short branches and grow fast beyond
// depth 4: the depth-aware discrepancy has an interior argmin, which the
// schedule must find (checked against a scan of bounds::DepthAwareDiscrepancy).
TEST(KScheduleTest, DepthAwareBoundFindsTheInteriorArgmin) {
  const KSchedule s = KSchedule::Parse("bound:theorem=depth,form=tight,kmax=10");
  EXPECT_TRUE(s.depth_aware());
  Estimates est;
  const double gamma = 0.9;
  est.eps_pi = 0.05;
  est.eps_m_prime = 0.05;
  for (int j = 1; j <= 10; ++j) est.eps_m_prime_by_depth.push_back(j <= 4 ? 0.01 * j : 0.04 + 0.12 * (j - 4));
  bounds::DepthAwareInputs in;
  in.gamma = gamma;
  in.eps_pi = est.eps_pi;
  in.eps_m_prime_by_depth = est.eps_m_prime_by_depth;
  in.kind = bounds::DepthErrorKind::kCumulative;
  int best_k = 1;
  double best = 1e300;
  for (int k = 1; k <= 10; ++k) {
    in.k = k;
    const double c = bounds::DepthAwareDiscrepancy(bounds::Form::kTight, in);
    if (c < best) best = c, best_k = k;
  }
  ASSERT_GT(best_k, 1);
  ASSERT_LT(best_k, 10);
  EXPECT_EQ(s.At(0, &est, gamma).k, best_k);
  // Model error compounding faster per depth than the policy shift: k = 1.
  for (int j = 1; j <= 10; ++j) est.eps_m_prime_by_depth[j - 1] = std::min(1.0, 0.3 * j);
  EXPECT_EQ(s.At(0, &est, gamma).k, 1);
  // A flat cumulative error (no compounding) makes longer branches cheaper: k = kmax.
  est.eps_m_prime_by_depth.assign(10, 0.5);
  EXPECT_EQ(s.At(0, &est, gamma).k, 10);
  // Too few depths for kmax is an error naming the estimate.
  est.eps_m_prime_by_depth.resize(3);
  try {
    s.At(0, &est, gamma);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eps_m_prime_by_depth"), std::string::npos) << e.what();
  }
}

TEST(KScheduleTest, BoundNeedsEstimatesAndKeepsKBetweenChoices) {
  const KSchedule s = KSchedule::Parse("bound:every=5,kmax=10");
  EXPECT_THROW(s.At(0), std::invalid_argument);
  Estimates missing;
  try {
    s.At(0, &missing, 0.9);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not available"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.At(3, nullptr, 0.9, 7).k, 7);   // Not a choice epoch: keeps the previous k.
  EXPECT_EQ(s.At(3, nullptr, 0.9, 70).k, 10); // Clamped to kmax.
}

TEST(KScheduleTest, ToStringRoundTrips) {
  for (const char* spec : {"fixed:3", "linear:1,25,20,100", "m3po-h:80,130",
                           "bound:theorem=7,form=tight,kmax=12,every=2", "bound:theorem=depth,form=series,kmax=8,every=1"}) {
    const KSchedule s = KSchedule::Parse(spec);
    EXPECT_EQ(s.ToString(), spec);
    EXPECT_EQ(KSchedule::Parse(s.ToString()).ToString(), spec);
  }
  EXPECT_EQ(KSchedule::Parse("bound").ToString(), "bound:theorem=3,form=tight,kmax=25,every=1");
}

TEST(KScheduleTest, BadSpecsNameTheProblem) {
  const auto message = [](const std::string& spec) {
    try {
      KSchedule::Parse(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("fixed:0").find("K"), std::string::npos);
  EXPECT_NE(message("fixed:x").find("not a number"), std::string::npos);
  EXPECT_NE(message("linear:5,1,0,10").find("x <= y"), std::string::npos);
  EXPECT_NE(message("linear:1,5,10,10").find("a < b"), std::string::npos);
  EXPECT_NE(message("m3po-h:1").find("two values"), std::string::npos);
  EXPECT_NE(message("bound:theorem=2").find("3, 7 or depth"), std::string::npos);
  EXPECT_NE(message("bound:theorem=depth,form=published").find("no published form"), std::string::npos);
  EXPECT_NE(message("bound:colour=red").find("unknown option"), std::string::npos);
  EXPECT_NE(message("exponential:2").find("unknown schedule"), std::string::npos);
}

}  // namespace
}  // namespace m3po::agent
