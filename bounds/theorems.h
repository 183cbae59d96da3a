// The paper's performance bounds (Theorems 1-7) and MBPO's (Theorems 4.1-4.3),
// each evaluated in three forms. See docs/theory.md for every formula, the
// equations they come from, and where the printed closed forms are wrong.
#pragma once

#include <string>
#include <vector>

namespace m3po::bounds {

// Which inequality. T2 and T3 are the POMDP statements of T4 and T5 (Lemma 1
// maps the POMDP to its history MDP), so they evaluate to the same numbers.
enum class Theorem {
  kT1, kT2, kT3, kT4, kT5, kT6, kT7,
  kMbpo41, kMbpo42, kMbpo43,
};

// How the discrepancy C is evaluated.
enum class Form {
  kPublished,  // The closed form exactly as printed (Eqs. 2, 3, 10, 18, 28, 33, 37).
  kSeries,     // r_max * sum_t gamma^t (per-step L1 bound the proof states).
  kTight,      // As kSeries, every per-step L1 bound capped at 2 before summing.
};

// All theorems and forms, in a fixed order (for reports and sweeps).
const std::vector<Theorem>& AllTheorems();
const std::vector<Form>& AllForms();

// "1".."7", "mbpo-4.1", "mbpo-4.2", "mbpo-4.3".
std::string ToString(Theorem theorem);
// "published", "series", "tight".
std::string ToString(Form form);
// Parse the strings above; throws std::invalid_argument naming the value and
// listing the allowed ones.
Theorem ParseTheorem(const std::string& text);
Form ParseForm(const std::string& text);

// The longest branch a bound is evaluated at. The series and tight forms sum
// at least k terms and choosing k scans 1..k_max, so cost grows as k_max^2:
// at 10,000 a tight-form choice takes about half a second.
inline constexpr int kMaxBranchLength = 10000;

// The quantities a bound is a function of. Fields a theorem does not use are
// ignored by it (but still validated when set).
struct BoundInputs {
  double gamma = 0.99;       // Discount, in [0, 1).
  int k = 1;                 // Branch length (model rollout length), in [1, kMaxBranchLength].
  double eps_m = 0.0;        // Model error under pi_D (Definition 1), TV in [0, 1].
  double eps_pi = 0.0;       // Policy shift (Definition 2), TV in [0, 1].
  double eps_m_prime = 0.0;  // Model error under the current policy (Theorem 3/5), TV in [0, 1].
  double eps_r = 0.0;        // Reward error (Definition 4), reward units, >= 0.
  double r_max = 1.0;        // Reward bound (Definition 3), > 0.

  // Throws std::invalid_argument naming the first parameter out of range and
  // its allowed range.
  void Validate() const;
};

// What each theorem reads from BoundInputs.
struct TheoremUses {
  bool k = false;
  bool eps_m = false;
  bool eps_m_prime = false;
  bool eps_r = false;
};
TheoremUses Uses(Theorem theorem);

// Equation numbers of the printed statement, for reports ("Eq. 18").
std::string EquationOf(Theorem theorem);

// The discrepancy C with E_true[R] >= E_model[R] - C. Validates the inputs;
// the series forms additionally need 1 - gamma >= kMinSeriesOneMinusGamma.
double Discrepancy(Theorem theorem, Form form, const BoundInputs& in);

// A series evaluation with its truncation: terms t = 0..terms-1 were summed
// and tail_bound bounds what the omitted terms add (<= 1e-12 * value).
struct SeriesResult {
  double value = 0.0;
  long terms = 0;
  double tail_bound = 0.0;
};
// steps, if given, caches b_t = StepL1Bound(theorem, form, in, t), the
// summed per-step bounds without r_max or eps_r: entries already present are
// used as they are (so they must come from the same family StepBoundOf(theorem),
// form and inputs, or be absent), and it is extended to at least t = terms-1.
SeriesResult SeriesDiscrepancy(Theorem theorem, Form form, const BoundInputs& in,
                               std::vector<double>* steps = nullptr);

// The per-step bound on sum_{s,a} |p1_t(s,a) - p2_t(s,a)| at step t that the
// proof states (kSeries) or its capped version (kTight); unitless, before
// r_max. Reward terms of Theorems 6/7 are not included. Form must not be
// kPublished.
double StepL1Bound(Theorem theorem, Form form, const BoundInputs& in, long t);

// The theorem whose StepL1Bound this one's is: Theorems 2 and 6 use Theorem
// 4's, 3 and 7 use Theorem 5's, MBPO 4.1 is Theorem 1; the others their own.
Theorem StepBoundOf(Theorem theorem);

// The part of C that depends on eps_m: C(in) - C(in with eps_m = 0). Corollary 1
// compares it between Theorem 1 and Theorem 2 at k = 1.
double EpsMTerm(Theorem theorem, Form form, const BoundInputs& in);

// Why form cannot be evaluated at gamma, or "" if it can: the series and
// tight forms need gamma <= 1 - kMinSeriesOneMinusGamma. The message names
// gamma, the limit and the reason.
std::string FormUnavailable(Form form, double gamma);

// Series forms sum until the tail is below this fraction of the sum.
inline constexpr double kSeriesRelativeTolerance = 1e-12;
// Below this 1 - gamma the series needs more than ~4e6 terms; refused
// (gamma = 1 - kMinSeriesOneMinusGamma itself is accepted).
inline constexpr double kMinSeriesOneMinusGamma = 1e-5;

}  // namespace m3po::bounds
