// The trivial bound every discrepancy must beat to say anything. Returns lie
// in [-r_max / (1 - gamma), r_max / (1 - gamma)] (Definition 3), so any two
// differ by at most 2 r_max / (1 - gamma); with model rewards within eps_r of
// the true ones (Definition 4) the model's return moves by up to
// eps_r / (1 - gamma) more. A C at or above that is vacuous: the theorem then
// states nothing the trivial bound does not (docs/theory.md, "The three
// forms": the tight form never exceeds it, and sits at it when every per-step
// bound is capped).
#pragma once

#include "bounds/depth_aware.h"
#include "bounds/theorems.h"

namespace m3po::bounds {

// (2 r_max + eps_r) / (1 - gamma); gamma in [0, 1), r_max > 0, eps_r >= 0.
double TrivialBound(double gamma, double r_max, double eps_r);
// For a theorem's inputs: eps_r counts only where the theorem uses it (6, 7).
double TrivialBound(Theorem theorem, const BoundInputs& in);
// For the depth-aware discrepancy (its eps_r term is Theorem 7's).
double TrivialBound(const DepthAwareInputs& in);

// Relative slack below the trivial bound that still counts as at it: the
// series forms stop at a tail of 1e-12 of their sum (kSeriesRelativeTolerance)
// and round, so a capped C can sit that far below it.
inline constexpr double kVacuousRelativeSlack = 1e-9;

// C >= trivial (1 - kVacuousRelativeSlack), or C not finite.
bool IsVacuous(double discrepancy, double trivial);

}  // namespace m3po::bounds
