// The exact verifier: checks each theorem's inequality E_true >= E_model - C
// on finite instances, and searches for instances that break it.
// docs/theory.md, "Exact verifier", documents every choice made here.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bounds/depth_aware.h"
#include "bounds/finite_mdp.h"
#include "bounds/instance_generator.h"
#include "bounds/statement.h"
#include "bounds/theorems.h"

namespace m3po::bounds {

// One (statement, form) on one instance.
struct CheckRow {
  Statement statement;
  Form form = Form::kPublished;
  double gap = 0.0;        // E_model - E_true, the side the statement bounds (reward units).
  double bound = 0.0;      // C of the statement and form at the instance's exact errors.
  // (gap - tolerance) / bound, > 1 exactly when violated; if bound <= 0: inf
  // when gap > tolerance, else 0.
  double ratio = 0.0;
  double tolerance = 0.0;  // Truncation tails plus rounding (absolute).
  bool violated = false;   // gap > bound + tolerance.
  // Series and tight forms only: the per-step L1 bound of the proof, checked at
  // every t < horizon against the exact sum_{s,a} |p_pi,t - p_model,t|.
  double max_step_ratio = 0.0;
  long step_violations = 0;
  long first_step_violation = -1;  // t, or -1.
};

// The gap a statement bounds: T1/MBPO 4.1 use the full model return, T6/T7
// the branched return with r_theta (Eq. 32), the others (the depth-aware
// discrepancy included, as Theorem 5's generalisation) Eq. 11.
double GapOf(const Statement& statement, const ExactResult& exact);

// The bound inputs from the exact errors.
BoundInputs InputsOf(const ExactResult& exact, const Instance& instance);
// The depth-aware inputs (needs exact.eps_by_depth / eps_by_step, i.e.
// ExactSettings::depth_errors): the profile of the given kind for depths 1..k.
DepthAwareInputs DepthInputsOf(const ExactResult& exact, const Instance& instance, DepthErrorKind kind);

// Checks one instance; working buffers are reused across calls.
class InstanceChecker {
 public:
  // Computes the exact quantities once, then one row per (statement, form)
  // pair that exists (HasForm), in that order.
  void Check(const Instance& instance, Convention convention, const std::vector<Statement>& statements,
             const std::vector<Form>& forms, std::vector<CheckRow>* rows);
  const ExactResult& exact() const { return exact_; }

 private:
  // The series (or tight) per-step bounds of theorem's family (StepBoundOf)
  // for at least t < at_least, computed once per instance and form.
  std::vector<double>& StepBounds(Theorem theorem, Form form, const BoundInputs& in, long at_least);
  ExactEvaluator evaluator_;
  ExactResult exact_;
  // Index 2 * theorem + (form == kTight): b_t of that family, and whether it
  // belongs to the current instance.
  std::vector<std::vector<double>> steps_;
  std::vector<bool> have_steps_;
  // (series key, value) of the series summed for the current instance.
  std::vector<std::pair<size_t, SeriesResult>> series_done_;
};

// Convenience: all rows for one instance.
std::vector<CheckRow> CheckInstance(const Instance& instance, Convention convention,
                                    const std::vector<Statement>& statements = AllStatements(),
                                    const std::vector<Form>& forms = AllForms());

enum class Search {
  kRandom,       // Independent instances from the generator.
  kAdversarial,  // Random restarts plus local improvement of gap/bound.
};
std::string ToString(Search search);       // "random", "adversarial"
Search ParseSearch(const std::string& text);  // throws std::invalid_argument

struct VerifierSettings {
  std::vector<Statement> statements = AllStatements();
  std::vector<Form> forms = AllForms();
  Convention convention = Convention::kPaper;
  Search search = Search::kRandom;
  // Random: instances checked (each against every statement and form).
  // Adversarial: instance evaluations per (statement, form), unless
  // budget_seconds > 0 limits it first; the last F - 1 of them (F forms of
  // the statement) re-check the other forms' worst instances.
  // At most kMaxInstances (about 10 minutes per statement at ~17,000 instances/s).
  static constexpr long kMaxInstances = 10'000'000;
  static constexpr double kMaxBudgetSeconds = 86400.0;  // A day per (statement, form).
  long instances = 1000;
  double budget_seconds = 0.0;  // Adversarial: wall-clock budget per (statement, form), half per round; 0 = none.
  // Adversarial: local steps without improvement before a restart.
  int patience = 60;
  std::uint64_t seed = 1;
  GeneratorSettings generator;
  // Throws std::invalid_argument naming the field, also when no (statement,
  // form) pair exists (the depth-aware discrepancy has no published form).
  void Validate() const;
};

// Per (statement, form): what the run found.
struct SummaryRow {
  Statement statement;
  Form form = Form::kPublished;
  Convention convention = Convention::kPaper;
  long checked = 0;
  double max_ratio = 0.0;
  long violations = 0;
  long step_violations = 0;  // Instances with a per-step bound violated (series/tight).
  bool has_worst = false;    // worst holds the instance with max_ratio.
  Instance worst;
  CheckRow worst_row;
};

class Verifier {
 public:
  explicit Verifier(VerifierSettings settings);  // Validates.
  std::vector<SummaryRow> Run();

 private:
  std::vector<SummaryRow> RunRandom();
  std::vector<SummaryRow> RunAdversarial();
  VerifierSettings settings_;
  InstanceChecker checker_;
};

// Adversarial search: the forms of a statement are searched in two rounds,
// each form in turn with half its budget, and every restart starts from the
// next of the best points found so far for any of them (up to this many kept).
inline constexpr int kSearchSeeds = 8;

}  // namespace m3po::bounds
