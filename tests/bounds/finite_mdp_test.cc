#include "bounds/finite_mdp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace m3po::bounds {
namespace {

// Two states, two actions: action 0 stays, action 1 switches; pi = pi_D
// switches in state 0 and stays in state 1; s_0 = 0; r(s, a) distinct.
Instance TwoStateChain(double gamma) {
  Instance in;
  FiniteMdp& m = in.mdp;
  m.gamma = gamma;
  m.mu0 = Eigen::Vector2d(1.0, 0.0);
  m.p.setZero(2, 4);
  m.p(0, 0 * 2 + 0) = 1.0;  // stay
  m.p(1, 0 * 2 + 1) = 1.0;
  m.p(0, 1 * 2 + 1) = 1.0;  // switch
  m.p(1, 1 * 2 + 0) = 1.0;
  m.p_theta = m.p;
  m.pi.resize(2, 2);
  m.pi << 0.0, 1.0, 1.0, 0.0;
  m.pi_data = m.pi;
  m.r.resize(2, 2);
  m.r << 0.1, 0.2, 0.3, 0.4;
  m.r_theta = m.r;
  in.k = 1;
  return in;
}

ExactSettings Settings(Convention c) {
  ExactSettings s;
  s.convention = c;
  return s;
}

// Rounding of ~300-3000 summed terms of size <= 1/(1-gamma) <= 100.
constexpr double kTol = 1e-11;

TEST(FiniteMdpTest, TwoStateChainClosedForms) {
  // By hand, gamma = 1/2 (test comment derivations):
  // standard: r(0,1) + gamma/(1-gamma) r(1,0) = 0.2 + 0.3 = 0.5.
  // paper: a_0 = 1 (pi at an independent copy of s_0 = 0), a_1 = pi(s_0) = 1
  //   moves to s_1 = 1, then a = 0 forever: 0.2 + 0.5*0.4 + 0.25/0.5*0.3 = 0.55.
  const Instance in = TwoStateChain(0.5);
  const ExactResult std_r = ExactReturns(in, Settings(Convention::kStandard));
  const ExactResult pap_r = ExactReturns(in, Settings(Convention::kPaper));
  EXPECT_NEAR(0.5, std_r.true_return, kTol);
  EXPECT_NEAR(0.55, pap_r.true_return, kTol);
  for (const ExactResult* r : {&std_r, &pap_r}) {
    // p_theta = p and pi = pi_D: every return equal, every error zero.
    EXPECT_NEAR(r->true_return, r->model_return, kTol);
    EXPECT_NEAR(r->true_return, r->branched_return, kTol);
    EXPECT_NEAR(r->true_return, r->branched_return_hat, kTol);
    EXPECT_EQ(0.0, r->eps_m);
    EXPECT_EQ(0.0, r->eps_m_prime);
    EXPECT_EQ(0.0, r->eps_pi);
    EXPECT_EQ(0.0, r->eps_r);
    EXPECT_DOUBLE_EQ(0.4, r->r_max);
  }
}

TEST(FiniteMdpTest, TwoStateChainWithModelError) {
  // The model's switch from state 0 lands in either state with probability
  // 1/2: TV = 1/2 at (0, 1), which pi_D takes at t = 0 only, so eps_m = 1/2.
  Instance in = TwoStateChain(0.5);
  in.mdp.p_theta(0, 1 * 2 + 0) = 0.5;
  in.mdp.p_theta(0, 1 * 2 + 1) = 0.5;
  const ExactResult r = ExactReturns(in, Settings(Convention::kStandard));
  EXPECT_NEAR(0.5, r.eps_m, kTol);
  EXPECT_NEAR(0.5, r.eps_m_prime, kTol);
  // Full model chain: P(s_t = 0) = 2^-t, so sum_t g^t [2^-t 0.2 + (1 - 2^-t) 0.3]
  // = 0.2/(1 - g/2) + 0.3 (1/(1-g) - 1/(1-g/2)) = 0.2/0.75 + 0.3 * 2/3.
  EXPECT_NEAR(0.2 / 0.75 + 0.2, r.model_return, kTol);
  // k = 1: the branch at t = 1 starts at s_0 = 0 (reward 0.5*0.2 + 0.5*0.3),
  // later ones at s = 1: 0.2 + 0.5*0.25 + 0.25/0.5*0.3 = 0.475.
  EXPECT_NEAR(0.475, r.branched_return, kTol);
  EXPECT_NEAR(0.5, r.true_return, kTol);
}

// Independent reference: plain loops over Eqs. 11-15 (each branch propagated
// separately from p_{pi_D}(s_i) with explicit matrix powers), both conventions.
struct Reference {
  double true_return, model_return, branched, branched_hat, eps_m, eps_mp, eps_pi, eps_r;
};

Reference Brute(const Instance& in, Convention c, long T) {
  const FiniteMdp& m = in.mdp;
  const int S = m.num_states(), A = m.num_actions();
  const bool paper = c == Convention::kPaper;
  using Dist = std::vector<double>;
  auto step = [&](const Dist& x, const Eigen::MatrixXd& K, const Eigen::MatrixXd& pol) {
    Dist y(S, 0.0);
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a)
        for (int s2 = 0; s2 < S; ++s2) y[s2] += x[s] * pol(s, a) * K(s, a * S + s2);
    return y;
  };
  // Pair at time t given the state at t (standard) or at t-1 (paper).
  auto pair = [&](const Dist& x, const Eigen::MatrixXd& K, const Eigen::MatrixXd& pol) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(S, A);
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        if (!paper) {
          d(s, a) = x[s] * pol(s, a);
        } else {
          for (int s2 = 0; s2 < S; ++s2) d(s2, a) += x[s] * pol(s, a) * K(s, a * S + s2);
        }
      }
    return d;
  };
  auto pair0 = [&](const Eigen::MatrixXd& pol) {
    Eigen::MatrixXd d(S, A);
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        double nu = 0.0;
        for (int s2 = 0; s2 < S; ++s2) nu += m.mu0(s2) * pol(s2, a);
        d(s, a) = paper ? m.mu0(s) * nu : m.mu0(s) * pol(s, a);
      }
    return d;
  };
  std::vector<Dist> data(T), truth(T), model(T);
  Dist mu(m.mu0.data(), m.mu0.data() + S);
  data[0] = truth[0] = model[0] = mu;
  for (long t = 1; t < T; ++t) {
    data[t] = step(data[t - 1], m.p, m.pi_data);
    truth[t] = step(truth[t - 1], m.p, m.pi);
    model[t] = step(model[t - 1], m.p_theta, m.pi);
  }
  auto tv = [&](int s, int a) {
    double v = 0.0;
    for (int s2 = 0; s2 < S; ++s2) v += std::fabs(m.P(s, a, s2) - m.PTheta(s, a, s2));
    return 0.5 * v;
  };
  Reference ref{};
  for (int s = 0; s < S; ++s) {
    double v = 0.0;
    for (int a = 0; a < A; ++a) v += std::fabs(m.pi(s, a) - m.pi_data(s, a));
    ref.eps_pi = std::max(ref.eps_pi, 0.5 * v);
  }
  double g = 1.0;
  for (long t = 0; t < T; ++t, g *= m.gamma) {
    Eigen::MatrixXd dt, dm, dbr;
    if (t == 0) {
      dt = dm = pair0(m.pi);
      dbr = pair0(m.pi_data);
    } else {
      dt = paper ? pair(truth[t - 1], m.p, m.pi) : pair(truth[t], m.p, m.pi);
      dm = paper ? pair(model[t - 1], m.p_theta, m.pi) : pair(model[t], m.p_theta, m.pi);
      const long n = std::min<long>(t, in.k);
      dbr = Eigen::MatrixXd::Zero(S, A);
      for (long i = t - n; i < t; ++i) {  // branch from p_{pi_D}(s_i), t - i model steps
        Dist x = data[i];
        const long steps = paper ? t - i - 1 : t - i;
        for (long j = 0; j < steps; ++j) x = step(x, m.p_theta, m.pi);
        dbr += pair(x, m.p_theta, m.pi) / static_cast<double>(n);
      }
    }
    ref.true_return += g * (dt.array() * m.r.array()).sum();
    ref.model_return += g * (dm.array() * m.r.array()).sum();
    ref.branched += g * (dbr.array() * m.r.array()).sum();
    ref.branched_hat += g * (dbr.array() * m.r_theta.array()).sum();
    ref.eps_r = std::max(ref.eps_r, (dbr.array() * (m.r - m.r_theta).array().abs()).sum());
    double em = 0.0, emp = 0.0;
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        em += data[t][s] * m.pi_data(s, a) * tv(s, a);
        emp += truth[t][s] * m.pi(s, a) * tv(s, a);
      }
    ref.eps_m = std::max(ref.eps_m, em);
    ref.eps_mp = std::max(ref.eps_mp, emp);
  }
  return ref;
}

Eigen::MatrixXd RandomRows(std::mt19937_64& rng, int rows, int cols) {
  std::exponential_distribution<double> e(1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = e(rng);
    m.row(i) /= m.row(i).sum();
  }
  return m;
}

Instance RandomInstance(std::mt19937_64& rng, int S, int A, double gamma, int k) {
  Instance in;
  FiniteMdp& m = in.mdp;
  m.gamma = gamma;
  m.mu0 = RandomRows(rng, 1, S).row(0).transpose();
  m.p.resize(S, A * S);
  m.p_theta.resize(S, A * S);
  for (int a = 0; a < A; ++a) {
    m.p.middleCols(a * S, S) = RandomRows(rng, S, S);
    m.p_theta.middleCols(a * S, S) = RandomRows(rng, S, S);
  }
  m.pi = RandomRows(rng, S, A);
  m.pi_data = RandomRows(rng, S, A);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  m.r = Eigen::MatrixXd::NullaryExpr(S, A, [&]() { return u(rng); });
  m.r_theta = Eigen::MatrixXd::NullaryExpr(S, A, [&]() { return u(rng); });
  in.k = k;
  return in;
}

TEST(FiniteMdpTest, MatchesBruteForceEqs11To15) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const int S = 2 + trial % 4, A = 1 + trial % 3, k = 1 + (trial * 5) % 9;
    const Instance in = RandomInstance(rng, S, A, 0.6 + 0.02 * trial, k);
    for (Convention c : {Convention::kPaper, Convention::kStandard}) {
      const ExactResult r = ExactReturns(in, Settings(c));
      const Reference b = Brute(in, c, r.horizon);
      SCOPED_TRACE("trial " + std::to_string(trial) + " " + ToString(c));
      EXPECT_NEAR(b.true_return, r.true_return, kTol);
      EXPECT_NEAR(b.model_return, r.model_return, kTol);
      EXPECT_NEAR(b.branched, r.branched_return, kTol);
      EXPECT_NEAR(b.branched_hat, r.branched_return_hat, kTol);
      EXPECT_NEAR(b.eps_m, r.eps_m, 1e-14);
      EXPECT_NEAR(b.eps_mp, r.eps_m_prime, 1e-14);
      EXPECT_NEAR(b.eps_pi, r.eps_pi, 1e-15);
      EXPECT_NEAR(b.eps_r, r.eps_r, 1e-14);
    }
  }
}

TEST(FiniteMdpTest, TrueReturnMatchesLinearSolve) {
  // Closed forms: standard J = mu0^T (I - g P_pi)^-1 r_pi; paper
  // J = E_{d_0}[r] + g mu0^T (I - g P_pi)^-1 rho, rho(s) = sum_a pi(a|s) sum_s' p(s'|s,a) r(s',a).
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const int S = 3 + trial % 3, A = 2 + trial % 2;
    const Instance in = RandomInstance(rng, S, A, 0.5 + 0.049 * trial, 3);
    const FiniteMdp& m = in.mdp;
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(S, S);
    Eigen::VectorXd r_pi = Eigen::VectorXd::Zero(S), rho = Eigen::VectorXd::Zero(S);
    for (int s = 0; s < S; ++s)
      for (int a = 0; a < A; ++a) {
        r_pi(s) += m.pi(s, a) * m.r(s, a);
        for (int s2 = 0; s2 < S; ++s2) {
          P(s, s2) += m.pi(s, a) * m.P(s, a, s2);
          rho(s) += m.pi(s, a) * m.P(s, a, s2) * m.r(s2, a);
        }
      }
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(S, S);
    const Eigen::RowVectorXd occ = (I - m.gamma * P).transpose().lu().solve(m.mu0).transpose();
    const double standard = occ.dot(r_pi);
    const Eigen::RowVectorXd nu = m.mu0.transpose() * m.pi;
    const double paper = (m.mu0.transpose() * m.r * nu.transpose()).value() + m.gamma * occ.dot(rho);
    EXPECT_NEAR(standard, ExactReturns(in, Settings(Convention::kStandard)).true_return, 1e-10);
    EXPECT_NEAR(paper, ExactReturns(in, Settings(Convention::kPaper)).true_return, 1e-10);
  }
}

TEST(FiniteMdpTest, HorizonMeetsTheTruncationRule) {
  const Instance in = TwoStateChain(0.9);
  const ExactResult r = ExactReturns(in, Settings(Convention::kPaper));
  // gamma^T * 0.4 / 0.1 < 1e-12 first at T = 276 (log(2.5e-13) / log(0.9) = 275.4).
  EXPECT_EQ(276, r.horizon);
  EXPECT_LT(r.tail_bound, 1e-12);
  EXPECT_GE(r.tail_bound, 0.9 * 1e-12);
}

void ExpectThrowsWith(const Instance& in, const std::string& part) {
  try {
    ExactReturns(in);
    FAIL() << "no error; expected one mentioning '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find(part)) << e.what();
  }
}

TEST(FiniteMdpTest, BadInputIsAnErrorNamingTheField) {
  Instance in = TwoStateChain(0.9);
  {
    Instance b = in;
    b.mdp.p(0, 0) = 0.9;  // p(.|0, 0) sums to 0.9
    ExpectThrowsWith(b, "p(.|s=0, a=0) must sum to 1");
  }
  {
    Instance b = in;
    b.mdp.p_theta(1, 0) = -0.5;
    b.mdp.p_theta(1, 1) = 1.5;
    ExpectThrowsWith(b, "p_theta(.|s=1, a=0): entry 0 must be a probability");
  }
  {
    Instance b = in;
    b.mdp.pi_data.resize(3, 2);
    ExpectThrowsWith(b, "pi_data must be 2 x 2");
  }
  {
    Instance b = in;
    b.mdp.gamma = 1.0;
    ExpectThrowsWith(b, "gamma must be in [0, 1)");
  }
  {
    Instance b = in;
    b.mdp.mu0 = (Eigen::VectorXd(2) << 0.5, 0.4).finished();
    ExpectThrowsWith(b, "mu0 must sum to 1");
  }
  {
    Instance b = in;
    b.k = 0;
    ExpectThrowsWith(b, "k must be an integer >= 1");
  }
  {
    Instance b = in;
    b.mdp.r_max = 0.3;
    ExpectThrowsWith(b, "r_max must be >= max |r(s, a)|");
  }
  {
    Instance b = in;
    b.mdp.r(0, 0) = std::nan("");
    ExpectThrowsWith(b, "r(0, 0) must be finite");
  }
  EXPECT_THROW(ParseConvention("usual"), std::invalid_argument);
  EXPECT_EQ(Convention::kStandard, ParseConvention("standard"));
}

}  // namespace
}  // namespace m3po::bounds
