// The uniform random policy of the first exploration steps, seen from a
// tanh-squashed Gaussian policy: U((-1, 1)^d) in the policy's tanh space
// (the action box scaled affinely) is, before tanh, the product of d logistic
// distributions of scale 1/2, with density prod_d sech^2(u_d) / 2. tanh is a
// bijection, so KL and TV against a pre-tanh Gaussian N(mu, diag(sigma^2))
// are those of the two pre-tanh laws (as in gaussian.h).
//
// Shapes: mean and log_std (rows x dims), one Gaussian per row; outputs are
// (rows) vectors, preallocated by the caller.
#pragma once

#include <random>

#include "estimators/gaussian.h"

namespace m3po::estimators {

// log of the pre-tanh density of the uniform policy at u, one dimension:
// log(sech^2(u) / 2), stable for large |u|.
double LogUniformPreTanhDensity(double u);

// Per row: KL(U || N(mean, diag(exp(log_std)^2))), nats, in closed form. Per
// dimension, with E_U[u] = 0 and E_U[u^2] = pi^2 / 12 (logistic, scale 1/2)
// and the logistic's entropy log(1/2) + 2:
//   KL_d = log sigma + (pi^2 / 12 + mu^2) / (2 sigma^2) + log(2 pi) / 2 - 2 + log 2.
void KlUniformRows(const MatrixRef& mean, const MatrixRef& log_std, Eigen::Ref<Eigen::VectorXd> kl);

// Monte Carlo TV per row between N(mean, diag(sigma^2)) and U, unbiased, with
// its standard error: TV = E_m[|p - q| / (p + q)], m = (p + q) / 2, each of
// `samples` draws a pair x_p ~ N, x_q ~ U (pre-tanh) and averages
// |tanh(L/2)| at both (L = log p - log q), as TvMonteCarloRows does. Consumes
// rows * samples * dims normals and as many uniforms from rng; samples >= 2.
void TvUniformMonteCarloRows(const MatrixRef& mean, const MatrixRef& log_std, int samples,
                             std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> tv,
                             Eigen::Ref<Eigen::VectorXd> std_error);

}  // namespace m3po::estimators
