#include "bounds/trivial_bound.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace m3po::bounds {

double TrivialBound(double gamma, double r_max, double eps_r) {
  if (!(gamma >= 0.0 && gamma < 1.0)) throw std::invalid_argument("gamma must be in [0, 1), got " + std::to_string(gamma));
  if (!(r_max > 0.0)) throw std::invalid_argument("r_max must be > 0, got " + std::to_string(r_max));
  if (!(eps_r >= 0.0)) throw std::invalid_argument("eps_r must be >= 0, got " + std::to_string(eps_r));
  return (2.0 * r_max + eps_r) / (1.0 - gamma);
}

double TrivialBound(Theorem theorem, const BoundInputs& in) {
  return TrivialBound(in.gamma, in.r_max, Uses(theorem).eps_r ? in.eps_r : 0.0);
}

double TrivialBound(const DepthAwareInputs& in) { return TrivialBound(in.gamma, in.r_max, in.eps_r); }

bool IsVacuous(double discrepancy, double trivial) {
  return !(discrepancy < trivial * (1.0 - kVacuousRelativeSlack));
}

}  // namespace m3po::bounds
