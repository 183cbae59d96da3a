#include "agent/model/maml_model.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "agent/model/maml_network.h"
#include "tests/agent/nn/grad_check.h"

namespace m3po::agent {
namespace {

using nn::testing::MatrixD;
using nn::testing::RandomMatrix;

// J(theta) = L_out(theta - alpha grad L_in(theta)), evaluated with first-order pieces only.
double MetaObjective(MamlNetwork<double>& net, const MamlParams<double>& p, const MatrixD& xi, const MatrixD& ti,
                     const MatrixD& xo, const MatrixD& to, double alpha) {
  MamlParams<double> g, adapted, unused;
  net.LossAndGrad(p, xi, ti, &g);
  adapted.SetSum(p, -alpha, g);
  return net.LossAndGrad(adapted, xo, to, &unused);
}

struct MetaCase {
  MamlNetwork<double> net;
  MamlParams<double> p;
  MatrixD xi, ti, xo, to;
};

MetaCase MakeCase(nn::ActivationKind act, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  MetaCase c{MamlNetwork<double>({3, 6, 5, 2}, act), {}, {}, {}, {}, {}};
  c.p = c.net.Initial(rng);
  c.xi = RandomMatrix(7, 3, rng);
  c.ti = RandomMatrix(7, 2, rng);
  c.xo = RandomMatrix(5, 3, rng);
  c.to = RandomMatrix(5, 2, rng);
  return c;
}

// The largest relative error of the meta-gradient (second or first order)
// against central differences of J, over every parameter entry.
double MetaGradientError(MetaCase& c, double alpha, bool first_order) {
  MamlParams<double> meta;
  meta.ZeroLike(c.p);
  c.net.AccumulateMetaGradient(c.p, c.xi, c.ti, c.xo, c.to, alpha, first_order, 1.0, &meta);
  const auto loss = [&] { return MetaObjective(c.net, c.p, c.xi, c.ti, c.xo, c.to, alpha); };
  double worst = 0;
  for (int l = 0; l < c.p.layers(); ++l) {
    worst = std::max(worst, nn::testing::MaxRelativeError(loss, &c.p.w[l], meta.w[l], 1e-6, 1e-7));
    worst = std::max(worst, nn::testing::MaxRelativeError(loss, &c.p.b[l], meta.b[l], 1e-6, 1e-7));
  }
  return worst;
}

// The exact second-order meta-gradient (the R-operator Hessian-vector
// product through the inner step) matches finite differences of
// J(theta) = L_out(theta - alpha grad L_in(theta)) in double. Tolerance: the
// central difference's error is ~1e-9 relative here (grad_check.h); 1e-5
// leaves room for entries near the floor. ReLU has f'' = 0 and tanh does not,
// so both branches of the R-operator are checked.
TEST(MamlNetworkTest, SecondOrderMetaGradientMatchesFiniteDifferences) {
  for (nn::ActivationKind act : {nn::ActivationKind::kTanh, nn::ActivationKind::kRelu}) {
    MetaCase c = MakeCase(act, 3);
    EXPECT_LT(MetaGradientError(c, 0.3, /*first_order=*/false), 1e-5) << nn::ActivationName(act);
  }
}

// First-order MAML drops alpha H_in v: against the same finite differences it
// is off by far more than the tolerance (here, with alpha = 0.3, by more than
// 1 %), which is why second order is the default. At alpha -> 0 the two agree.
TEST(MamlNetworkTest, FirstOrderMetaGradientDiffersByTheHessianTerm) {
  MetaCase c = MakeCase(nn::ActivationKind::kTanh, 3);
  EXPECT_GT(MetaGradientError(c, 0.3, /*first_order=*/true), 1e-2);
  EXPECT_LT(MetaGradientError(c, 1e-7, /*first_order=*/true), 1e-5);
}

// Plain gradients of the MSE (the inner step's) against finite differences.
TEST(MamlNetworkTest, LossGradientMatchesFiniteDifferences) {
  MetaCase c = MakeCase(nn::ActivationKind::kTanh, 5);
  MamlParams<double> g, unused;
  c.net.LossAndGrad(c.p, c.xi, c.ti, &g);
  const auto loss = [&] { return c.net.LossAndGrad(c.p, c.xi, c.ti, &unused); };
  for (int l = 0; l < c.p.layers(); ++l) {
    EXPECT_LT(nn::testing::MaxRelativeError(loss, &c.p.w[l], g.w[l]), 1e-6);
    EXPECT_LT(nn::testing::MaxRelativeError(loss, &c.p.b[l], g.b[l]), 1e-6);
  }
  // Infer is the same function.
  MatrixD y;
  c.net.Infer(c.p, c.xi, &y);
  EXPECT_NEAR((y - c.ti).squaredNorm() / y.size(), loss(), 1e-12);
}

// A point with a hidden gain g (the task): v' = 0.8 v + g a, r = g a, with
// a ~ U(-1, 1). Without the task the best prediction of v' - v and r has an
// error of order g^2 E[a^2]; knowing g, the error is 0 (the known answer).
void AppendEpisode(double gain, int length, std::mt19937_64& rng, EpisodeStore* d) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Eigen::VectorXf o(1), a(1), next(1);
  o(0) = 0.5f * u(rng);
  d->BeginEpisode(o);
  for (int t = 0; t < length; ++t) {
    a(0) = u(rng);
    next(0) = 0.8f * o(0) + static_cast<float>(gain) * a(0);
    d->Append(a, static_cast<float>(gain) * a(0), next, false);
    o = next;
  }
}

TransitionRows Rows(const EpisodeStore& d, int e, int begin, int count) {
  TransitionRows r;
  r.Resize(count, 1, 1);
  for (int j = 0; j < count; ++j) {
    r.obs.row(j) = d.Observation(e, begin + j).transpose();
    r.action.row(j) = d.Action(e, begin + j).transpose();
    r.reward(j) = d.Reward(e, begin + j);
    r.next_obs.row(j) = d.NextObservation(e, begin + j).transpose();
  }
  return r;
}

// GrBAL's premise: after meta-training on gains +-0.5, +-1, +-1.5, one inner
// step on the last M = 16 transitions of an episode with the unseen gain
// 1.25 lowers the error on the following K = 16 transitions well below the
// unadapted model's (which cannot know the sign or size of g).
TEST(MamlModelTest, InnerStepLowersTheErrorOnAnUnseenTask) {
  MamlSettings s;
  s.hidden = {32, 32};
  s.max_epochs = 60;
  s.inner_lr = 0.05;
  s.lr = 3e-3;
  MamlModel model(1, 1, s, 7);
  WindowLayout layout{1, 1, 16};
  EpisodeStore d(layout);
  std::mt19937_64 rng(1);
  const double gains[] = {0.5, -0.5, 1.0, -1.0, 1.5, -1.5};
  for (int e = 0; e < 60; ++e) AppendEpisode(gains[e % 6], 100, rng, &d);
  for (int round = 0; round < 4; ++round) ASSERT_TRUE(model.MetaTrain(d, rng).finite);

  double before = 0, after = 0;
  for (int trial = 0; trial < 5; ++trial) {
    EpisodeStore test(layout);
    AppendEpisode(1.25, 32, rng, &test);
    const TransitionRows past = Rows(test, 0, 0, 16), future = Rows(test, 0, 16, 16);
    MamlParams<float> adapted;
    model.Adapt(past, &adapted);
    before += model.Loss(model.params(), future);
    after += model.Loss(adapted, future);
  }
  std::printf("unseen gain 1.25: normalised MSE %.4f unadapted, %.4f adapted\n", before / 5, after / 5);
  EXPECT_LT(after, 0.5 * before);
}

// Same seed, same data: the same model; the state round-trips bit for bit.
TEST(MamlModelTest, MetaTrainIsDeterministicAndTheStateRoundTrips) {
  MamlSettings s;
  s.hidden = {8};
  s.max_epochs = 2;
  WindowLayout layout{1, 1, 16};
  EpisodeStore d(layout);
  std::mt19937_64 data_rng(2);
  for (int e = 0; e < 4; ++e) AppendEpisode(1.0, 50, data_rng, &d);
  MamlModel a(1, 1, s, 3), b(1, 1, s, 3);
  std::mt19937_64 ra(4), rb(4);
  const ModelFitStats sa = a.MetaTrain(d, ra), sb = b.MetaTrain(d, rb);
  EXPECT_GT(sa.gradient_steps, 0);
  EXPECT_EQ(sa.train_loss, sb.train_loss);
  EXPECT_EQ(a.EncodeState(), b.EncodeState());
  MamlModel c(1, 1, s, 99);
  c.DecodeState(a.EncodeState(), "test");
  EXPECT_EQ(c.EncodeState(), a.EncodeState());
  EXPECT_THROW(c.DecodeState(a.EncodeState().substr(0, 40), "cut"), std::runtime_error);
}

TEST(MamlModelTest, BadSettingsNameTheParameter) {
  MamlSettings s;
  s.inner_lr = 0;
  try {
    s.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("l2a-inner-lr"), std::string::npos) << e.what();
  }
  s = MamlSettings();
  s.activation = "swish";
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace m3po::agent
