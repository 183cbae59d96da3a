#include "bounds/choose_k.h"

#include <stdexcept>
#include <string>

#include "bounds/trivial_bound.h"

namespace m3po::bounds {

KChoice ChooseK(Theorem theorem, Form form, const BoundInputs& in, int k_max) {
  if (k_max < 1 || k_max > kMaxBranchLength) {
    throw std::invalid_argument("k_max must be an integer in [1, " + std::to_string(kMaxBranchLength) + "], got " +
                                std::to_string(k_max));
  }
  BoundInputs at = in;
  at.k = 1;
  KChoice best;
  best.discrepancy_k1 = best.discrepancy = Discrepancy(theorem, form, at);
  for (int k = 2; k <= k_max; ++k) {
    at.k = k;
    const double c = Discrepancy(theorem, form, at);
    if (c < best.discrepancy) {
      best.k = k;
      best.discrepancy = c;
    }
  }
  best.trivial = TrivialBound(theorem, in);
  best.vacuous = IsVacuous(best.discrepancy, best.trivial);
  return best;
}

}  // namespace m3po::bounds
