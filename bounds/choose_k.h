// The branch length k that minimises a theorem's discrepancy.
#pragma once

#include "bounds/theorems.h"

namespace m3po::bounds {

struct KChoice {
  int k = 1;                    // argmin over [1, k_max]; the smallest k on ties.
  double discrepancy = 0.0;     // C at k.
  double discrepancy_k1 = 0.0;  // C at k = 1, for comparison.
  double trivial = 0.0;         // TrivialBound of the inputs (bounds/trivial_bound.h).
  bool vacuous = false;         // C at k is at or above it: every k is vacuous, k carries no signal.
};

// Scans k = 1..k_max (in.k is ignored). Throws std::invalid_argument for
// k_max < 1 or invalid inputs. Degenerate cases (docs/theory.md): Theorems
// 2/4/6 always give 1 (C grows with k); Theorem 1 and MBPO 4.1 do not depend
// on k (1); the published and series forms of Theorems 3/5/7 give 1 when
// eps_m' > eps_pi and k_max when eps_m' < eps_pi.
KChoice ChooseK(Theorem theorem, Form form, const BoundInputs& in, int k_max);

}  // namespace m3po::bounds
