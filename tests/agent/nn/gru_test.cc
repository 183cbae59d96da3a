#include "agent/nn/gru.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/agent/nn/grad_check.h"

namespace m3po::agent::nn {
namespace {

using testing::MatrixD;

// Reference GRU for one row, written from the equations with scalar loops
// (independent of the vectorised implementation). w_* are read from the
// layer's stacked parameters through the ParamList.
Eigen::VectorXd ReferenceGru(const ParamList<double>& p, const Eigen::RowVectorXd& xrow, int steps, int in, int hd,
                             int length) {
  const MatrixD &wi = *p[0].value, &wh = *p[1].value, &bi = *p[2].value, &bh = *p[3].value;
  auto sig = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  Eigen::VectorXd h = Eigen::VectorXd::Zero(hd);
  for (int t = steps - length; t < steps; ++t) {
    Eigen::VectorXd hn(hd);
    for (int j = 0; j < hd; ++j) {
      double ar = bi(0, j) + bh(0, j), az = bi(0, hd + j) + bh(0, hd + j), xn = bi(0, 2 * hd + j),
             hh = bh(0, 2 * hd + j);
      for (int k = 0; k < in; ++k) {
        const double xv = xrow(t * in + k);
        ar += xv * wi(k, j);
        az += xv * wi(k, hd + j);
        xn += xv * wi(k, 2 * hd + j);
      }
      for (int k = 0; k < hd; ++k) {
        ar += h(k) * wh(k, j);
        az += h(k) * wh(k, hd + j);
        hh += h(k) * wh(k, 2 * hd + j);
      }
      const double r = sig(ar), z = sig(az), n = std::tanh(xn + r * hh);
      hn(j) = (1 - z) * n + z * h(j);
    }
    h = hn;
  }
  return h;
}

TEST(Gru, ForwardMatchesScalarReferenceWithLeftPadding) {
  std::mt19937_64 rng(20);
  const int in = 3, hd = 4, steps = 5, n = 4;
  Gru<double> gru(in, hd, rng);
  ParamList<double> p;
  gru.AppendParameters("gru/", &p);
  const MatrixD x = testing::RandomMatrix(n, steps * in, rng);
  Eigen::VectorXi len(n);
  len << 5, 3, 0, 1;
  const MatrixD h = gru.Forward(x, steps, len);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd ref = ReferenceGru(p, x.row(i), steps, in, hd, len(i));
    EXPECT_LE((h.row(i).transpose() - ref).cwiseAbs().maxCoeff(), 1e-14) << "row " << i;
  }
  EXPECT_EQ(h.row(2).squaredNorm(), 0.0);  // empty history -> h0 = 0
}

TEST(Gru, PaddedRowEqualsItsUnpaddedSequence) {
  std::mt19937_64 rng(21);
  const int in = 2, hd = 3;
  Gru<double> gru(in, hd, rng);
  const MatrixD x = testing::RandomMatrix(1, 6 * in, rng);
  Eigen::VectorXi len(1);
  len << 2;
  const MatrixD padded = gru.Forward(x, 6, len);
  const MatrixD last_two = x.rightCols(2 * in);
  const MatrixD plain = gru.Forward(last_two, 2, Eigen::VectorXi());
  EXPECT_LE((padded - plain).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Gru, StepEqualsForwardOneStepAtATime) {
  std::mt19937_64 rng(22);
  const int in = 2, hd = 5, steps = 4;
  Gru<double> gru(in, hd, rng);
  const MatrixD x = testing::RandomMatrix(3, steps * in, rng);
  const MatrixD full = gru.Forward(x, steps, Eigen::VectorXi());
  MatrixD h = MatrixD::Zero(3, hd), work;
  for (int t = 0; t < steps; ++t) gru.Step(x.middleCols(t * in, in), &h, &work);
  EXPECT_LE((h - full).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Gru, BpttGradientsMatchFiniteDifferencesWithAndWithoutDx) {
  std::mt19937_64 rng(23);
  const int in = 3, hd = 4, steps = 5, n = 4;
  Gru<double> gru(in, hd, rng);
  ParamList<double> p;
  gru.AppendParameters("gru/", &p);
  MatrixD x = testing::RandomMatrix(n, steps * in, rng);
  Eigen::VectorXi len(n);
  len << 5, 2, 0, 4;
  const MatrixD c = testing::RandomMatrix(n, hd, rng);
  auto forward = [&] { return gru.Forward(x, steps, len).cwiseProduct(c).sum(); };
  auto fb = [&] {
    gru.ZeroGrad();
    const double l = forward();
    gru.Backward(c);
    return l;
  };
  testing::ExpectParamGradientsMatch(p, fb, forward);
  fb();
  const MatrixD dx = gru.Backward(c);
  EXPECT_LE(testing::MaxRelativeError(forward, &x, dx), 1e-4);
  // Padded slots receive no gradient.
  EXPECT_EQ(dx.row(1).leftCols(3 * in).squaredNorm(), 0.0);
  EXPECT_EQ(dx.row(2).squaredNorm(), 0.0);
  // Without dx the parameter gradients are the same, bit for bit.
  fb();
  std::vector<MatrixD> full;
  for (const auto& q : p) full.push_back(*q.grad);
  gru.ZeroGrad();
  forward();
  gru.BackwardParamsOnly(c);
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(*p[i].grad, full[i]) << p[i].name;
  EXPECT_GT(full[0].squaredNorm(), 0.0);
}

TEST(Gru, RejectsBadShapesAndLengths) {
  std::mt19937_64 rng(24);
  Gru<float> gru(2, 3, rng);
  EXPECT_THROW(gru.Forward(Eigen::MatrixXf::Zero(2, 5), 3, Eigen::VectorXi()), std::invalid_argument);
  Eigen::VectorXi len(2);
  len << 1, 4;
  EXPECT_THROW(gru.Forward(Eigen::MatrixXf::Zero(2, 6), 3, len), std::invalid_argument);
  EXPECT_THROW(gru.Backward(Eigen::MatrixXf::Zero(2, 3)), std::logic_error);
}

}  // namespace
}  // namespace m3po::agent::nn
