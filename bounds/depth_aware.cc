#include "bounds/depth_aware.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bounds/trivial_bound.h"

namespace m3po::bounds {
namespace {

using Real = long double;  // The closed-form tails difference sums of size ~1/(1-gamma)^2.

constexpr double kCap = 2.0;  // Largest L1 distance between two distributions.

void CheckForm(Form form) {
  if (form == Form::kPublished) {
    throw std::invalid_argument(
        "form must be series or tight for the depth-aware discrepancy (it has no published form)");
  }
}

// sum_{t >= a} gamma^t and sum_{t >= a} t gamma^t (one pow for both).
struct Tails {
  Real geo = 0, lin = 0;
};
Tails TailsFrom(Real g, Real a) {
  const Real om = 1 - g, ga = std::pow(g, a);
  return {ga / om, ga * (a / om + g / (om * om))};
}

// sum_{t >= k} gamma^t f(a + b t), f = identity or min(2, .), b >= 0; at_k =
// TailsFrom(g, k), shared by every branch.
Real BranchTail(Real g, long k, const Tails& at_k, Real a, Real b, bool tight) {
  const Real kk = static_cast<Real>(k);
  if (!tight) return a * at_k.geo + b * at_k.lin;
  if (b == 0) return std::min<Real>(kCap, a) * at_k.geo;
  // First t >= k with a + b t >= 2; the affine part runs over [k, first).
  const Real root = (kCap - a) / b;
  // Beyond 1e15 steps gamma^t is 0 in long double for any gamma <= 1 - 1e-5.
  if (root > 1e15L) return a * at_k.geo + b * at_k.lin;
  Real first = std::max(kk, std::ceil(root));
  while (first > kk && a + b * (first - 1) >= kCap) first -= 1;
  while (a + b * first < kCap) first += 1;
  const Tails at_first = TailsFrom(g, first);
  const Real affine = a * (at_k.geo - at_first.geo) + b * (at_k.lin - at_first.lin);
  return affine + kCap * at_first.geo;
}

}  // namespace

std::string ToString(DepthErrorKind kind) {
  return kind == DepthErrorKind::kCumulative ? "depth" : "depth-per-step";
}

bool ParseDepthErrorKind(const std::string& text, DepthErrorKind* kind) {
  for (DepthErrorKind k : {DepthErrorKind::kCumulative, DepthErrorKind::kPerStep}) {
    if (ToString(k) == text) {
      *kind = k;
      return true;
    }
  }
  return false;
}

void DepthAwareInputs::Validate() const {
  std::ostringstream msg;
  if (!std::isfinite(gamma) || gamma < 0.0 || gamma >= 1.0) {
    msg << "gamma must be in [0, 1), got " << gamma;
    throw std::invalid_argument(msg.str());
  }
  if (k < 1) throw std::invalid_argument("k must be an integer >= 1, got " + std::to_string(k));
  if (!std::isfinite(eps_pi) || eps_pi < 0.0 || eps_pi > 1.0) {
    msg << "eps_pi must be in [0, 1] (a total-variation distance), got " << eps_pi;
    throw std::invalid_argument(msg.str());
  }
  if (eps_m_prime_by_depth.size() < static_cast<size_t>(k)) {
    msg << "eps_m_prime_by_depth must hold at least k = " << k << " depths, got "
        << eps_m_prime_by_depth.size();
    throw std::invalid_argument(msg.str());
  }
  for (size_t d = 0; d < eps_m_prime_by_depth.size(); ++d) {
    const double e = eps_m_prime_by_depth[d];
    if (!std::isfinite(e) || e < 0.0 || e > 1.0) {
      msg << "eps_m_prime_by_depth[" << d << "] (depth " << d + 1
          << ") must be in [0, 1] (a total-variation distance), got " << e;
      throw std::invalid_argument(msg.str());
    }
  }
  if (!std::isfinite(eps_r) || eps_r < 0.0) {
    msg << "eps_r must be finite and >= 0 (reward units), got " << eps_r;
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(r_max) || r_max <= 0.0) {
    msg << "r_max must be finite and > 0, got " << r_max;
    throw std::invalid_argument(msg.str());
  }
}

DepthAwareInputs ConstantDepthInputs(const BoundInputs& in, int depths) {
  in.Validate();
  if (depths < in.k) {
    throw std::invalid_argument("depths must be >= k = " + std::to_string(in.k) + ", got " +
                                std::to_string(depths));
  }
  DepthAwareInputs out;
  out.gamma = in.gamma;
  out.k = in.k;
  out.eps_pi = in.eps_pi;
  out.eps_m_prime_by_depth.assign(static_cast<size_t>(depths), in.eps_m_prime);
  out.kind = DepthErrorKind::kPerStep;
  out.eps_r = in.eps_r;
  out.r_max = in.r_max;
  return out;
}

double BranchModelError(const DepthAwareInputs& in, int j) {
  if (j < 1 || static_cast<size_t>(j) > in.eps_m_prime_by_depth.size()) {
    throw std::invalid_argument("j must be in [1, " + std::to_string(in.eps_m_prime_by_depth.size()) +
                                "], got " + std::to_string(j));
  }
  if (in.kind == DepthErrorKind::kCumulative) return in.eps_m_prime_by_depth[j - 1];
  double m = 0.0;
  for (int d = 0; d < j; ++d) m += in.eps_m_prime_by_depth[d];
  return m;
}

double DepthAwareStepL1Bound(Form form, const DepthAwareInputs& in, long t) {
  CheckForm(form);
  const bool tight = form == Form::kTight;
  const double ep = in.eps_pi;
  if (t == 0) return tight ? std::min(kCap, 2 * ep) : 2 * ep;  // Eq. 20 (term A).
  const long n = std::min<long>(t, in.k);
  const bool cumulative = in.kind == DepthErrorKind::kCumulative;
  double m = 0.0, sum = 0.0;
  for (long j = 1; j <= n; ++j) {
    // Branch of depth j: j model steps (2 M_j), t - j real steps under pi_D (Lemma 2).
    const double e = in.eps_m_prime_by_depth[j - 1];
    m = cumulative ? e : m + e;
    const double branch = 2 * m + 2 * static_cast<double>(t - j) * ep;
    sum += tight ? std::min(kCap, branch) : branch;
  }
  return sum / static_cast<double>(n);
}

double DepthAwareDiscrepancy(Form form, const DepthAwareInputs& in) {
  CheckForm(form);
  in.Validate();
  const std::string unavailable = FormUnavailable(form, in.gamma);
  if (!unavailable.empty()) throw std::invalid_argument(unavailable);
  const bool tight = form == Form::kTight;
  const Real g = in.gamma;
  const long k = in.k;
  // Steps t < k, term by term (their branch mixtures differ in size).
  Real head = 0, gt = 1;
  for (long t = 0; t < k; ++t, gt *= g) head += gt * DepthAwareStepL1Bound(form, in, t);
  // Steps t >= k: every t mixes the same k branches, branch j's term being
  // f(A_j + B t) with A_j = 2 M_j - 2 j eps_pi and B = 2 eps_pi (Eq. 30's shape).
  const Real b = 2 * static_cast<Real>(in.eps_pi);
  const bool cumulative = in.kind == DepthErrorKind::kCumulative;
  const Tails at_k = TailsFrom(g, static_cast<Real>(k));
  Real m = 0, tail = 0;
  for (long j = 1; j <= k; ++j) {
    const Real e = in.eps_m_prime_by_depth[j - 1];
    m = cumulative ? e : m + e;
    tail += BranchTail(g, k, at_k, 2 * m - b * static_cast<Real>(j), b, tight);
  }
  tail /= static_cast<Real>(k);
  const Real reward = static_cast<Real>(in.eps_r) / (1 - g);  // Eq. 35, summed from t = 0.
  return static_cast<double>(in.r_max * (head + tail) + reward);
}

KChoice ChooseKDepthAware(Form form, const DepthAwareInputs& in, int k_max) {
  if (k_max < 1 || k_max > kMaxBranchLength) {
    throw std::invalid_argument("k_max must be an integer in [1, " + std::to_string(kMaxBranchLength) + "], got " +
                                std::to_string(k_max));
  }
  if (in.eps_m_prime_by_depth.size() < static_cast<size_t>(k_max)) {
    throw std::invalid_argument("eps_m_prime_by_depth must hold at least k_max = " +
                                std::to_string(k_max) + " depths, got " +
                                std::to_string(in.eps_m_prime_by_depth.size()));
  }
  DepthAwareInputs at = in;
  at.k = 1;
  KChoice best;
  best.discrepancy_k1 = best.discrepancy = DepthAwareDiscrepancy(form, at);
  for (int k = 2; k <= k_max; ++k) {
    at.k = k;
    const double c = DepthAwareDiscrepancy(form, at);
    if (c < best.discrepancy * (1.0 - kChooseKRelativeTie)) {
      best.k = k;
      best.discrepancy = c;
    }
  }
  best.trivial = TrivialBound(in);
  best.vacuous = IsVacuous(best.discrepancy, best.trivial);
  return best;
}

}  // namespace m3po::bounds
