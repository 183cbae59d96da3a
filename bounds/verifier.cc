#include "bounds/verifier.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace m3po::bounds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool UsesFullModel(const Statement& s) {
  return !s.depth_aware && (s.theorem == Theorem::kT1 || s.theorem == Theorem::kMbpo41);
}
bool UsesModelReward(const Statement& s) {
  return !s.depth_aware && (s.theorem == Theorem::kT6 || s.theorem == Theorem::kT7);
}

// The part of the gap that exceeds the numerical tolerance, relative to the
// bound: > 1 exactly when gap > bound + tolerance (a violation). Without the
// tolerance, gaps at rounding level over bounds near 0 would read as huge
// ratios, and the adversarial search would chase them.
double Ratio(double gap, double bound, double tolerance) {
  if (bound > 0.0) return (gap - tolerance) / bound;
  return gap > tolerance ? kInf : 0.0;
}

// The instance parameters the adversarial search moves in: unconstrained
// reals mapped to valid kernels by row softmax, and mixture weights by a
// logistic; two flags pin p_theta = p and pi = pi_D exactly (the corners the
// published Theorems 6/7 fail at).
struct SearchPoint {
  int S = 2, A = 2, k = 1;
  double gamma = 0.9;
  Eigen::VectorXd mu;                 // (S)
  Eigen::MatrixXd p, q;               // (S x A*S): p and the model's alternative q
  Eigen::MatrixXd pi_data, pi_other;  // (S x A)
  Eigen::MatrixXd r, e;               // (S x A): r = tanh(r), r_theta = r + e (or + shift)
  double alpha = 0.0, beta = 0.0, shift = 0.0;
  bool exact_model = false, same_policy = false, shift_mode = false;
};

void SoftmaxRows(const Eigen::MatrixXd& logits, int begin, int n, Eigen::MatrixXd* out) {
  for (int i = 0; i < logits.rows(); ++i) {
    const Eigen::RowVectorXd l = logits.block(i, begin, 1, n);
    const Eigen::RowVectorXd e = (l.array() - l.maxCoeff()).exp().matrix();
    out->block(i, begin, 1, n) = e / e.sum();
  }
}

double Logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

void ToInstance(const SearchPoint& x, Instance* in) {
  const int S = x.S, A = x.A;
  FiniteMdp& m = in->mdp;
  in->k = x.k;
  m.gamma = x.gamma;
  Eigen::MatrixXd mu_row(1, S);
  SoftmaxRows(x.mu.transpose(), 0, S, &mu_row);
  m.mu0 = mu_row.row(0).transpose();
  m.p.resize(S, A * S);
  for (int a = 0; a < A; ++a) SoftmaxRows(x.p, a * S, S, &m.p);
  if (x.exact_model) {
    m.p_theta = m.p;
  } else {
    Eigen::MatrixXd q(S, A * S);
    for (int a = 0; a < A; ++a) SoftmaxRows(x.q, a * S, S, &q);
    const double alpha = Logistic(x.alpha);
    m.p_theta = (1.0 - alpha) * m.p + alpha * q;
  }
  m.pi_data.resize(S, A);
  SoftmaxRows(x.pi_data, 0, A, &m.pi_data);
  if (x.same_policy) {
    m.pi = m.pi_data;
  } else {
    Eigen::MatrixXd other(S, A);
    SoftmaxRows(x.pi_other, 0, A, &other);
    const double beta = Logistic(x.beta);
    m.pi = (1.0 - beta) * m.pi_data + beta * other;
  }
  m.r = x.r.array().tanh().matrix();
  m.r_theta = x.shift_mode ? Eigen::MatrixXd((m.r.array() + x.shift).matrix())
                           : Eigen::MatrixXd(m.r + x.e);
  m.r_max = 0.0;
}

SearchPoint RandomPoint(const GeneratorSettings& g, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> states(g.min_states, g.max_states);
  std::uniform_int_distribution<int> actions(g.min_actions, g.max_actions);
  std::uniform_int_distribution<int> ks(g.min_k, g.max_k);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SearchPoint x;
  x.S = states(rng);
  x.A = actions(rng);
  x.k = ks(rng);
  x.gamma = g.min_gamma + (g.max_gamma - g.min_gamma) * unit(rng);
  // Logit scale log-uniform in [0.3, 8]: large scales are near-deterministic.
  const double scale = std::exp(std::log(0.3) + (std::log(8.0) - std::log(0.3)) * unit(rng));
  std::normal_distribution<double> n(0.0, scale);
  const auto fill = [&](int rows, int cols) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(rows, cols, [&]() { return n(rng); }));
  };
  x.mu = fill(x.S, 1).col(0);
  x.p = fill(x.S, x.A * x.S);
  x.q = fill(x.S, x.A * x.S);
  x.pi_data = fill(x.S, x.A);
  x.pi_other = fill(x.S, x.A);
  std::normal_distribution<double> z(0.0, 1.0);
  x.r = Eigen::MatrixXd::NullaryExpr(x.S, x.A, [&]() { return z(rng); });
  x.e = Eigen::MatrixXd::NullaryExpr(x.S, x.A, [&]() { return 0.5 * z(rng); });
  x.alpha = 2.0 * z(rng);
  x.beta = 2.0 * z(rng);
  x.shift = z(rng);
  x.exact_model = unit(rng) < g.exact_model_probability;
  x.same_policy = unit(rng) < g.same_policy_probability;
  x.shift_mode = unit(rng) < g.shift_reward_probability;
  return x;
}

// One local move from x. Mostly Gaussian noise on every parameter (and a
// rare flip of each flag); otherwise one of three moves that change one
// error and nothing else: pi = pi_D exactly (eps_pi = 0), pi's mixture
// weight beta toward pi_D, or the model's weight alpha toward p (eps_m and
// eps_m' shrink by about e^2). The bounds are attained to first order as the
// errors vanish (docs/theory.md), and these reach that limit one error at a
// time; p_theta = p itself gives C = 0 = gap, which only the Gaussian flips try.
void Move(double step, std::mt19937_64& rng, SearchPoint* x) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double u = unit(rng);
  if (u < 0.1 && !x->same_policy) {
    x->same_policy = true;
    return;
  }
  if (u >= 0.1 && u < 0.2 && !x->same_policy) {
    x->beta -= 2.0;
    return;
  }
  if (u >= 0.2 && u < 0.3 && !x->exact_model) {
    x->alpha -= 2.0;
    return;
  }
  std::normal_distribution<double> n(0.0, step);
  const auto move = [&](Eigen::MatrixXd& m) { m = m.unaryExpr([&](double v) { return v + n(rng); }); };
  x->mu = x->mu.unaryExpr([&](double v) { return v + n(rng); });
  for (Eigen::MatrixXd* m : {&x->p, &x->q, &x->pi_data, &x->pi_other, &x->r, &x->e}) move(*m);
  x->alpha += n(rng);
  x->beta += n(rng);
  x->shift += n(rng);
  if (unit(rng) < 0.05) x->exact_model = !x->exact_model;
  if (unit(rng) < 0.05) x->same_policy = !x->same_policy;
  if (unit(rng) < 0.05) x->shift_mode = !x->shift_mode;
}

// The best point of each restart, kept for seeding the other forms.
struct Seed {
  double ratio = 0.0;
  SearchPoint point;
};

void Record(const Instance& in, const CheckRow& row, SummaryRow* s) {
  ++s->checked;
  if (row.violated) ++s->violations;
  if (row.step_violations > 0) ++s->step_violations;
  if (!s->has_worst || row.ratio > s->max_ratio) {
    s->max_ratio = row.ratio;
    s->has_worst = true;
    s->worst = in;
    s->worst_row = row;
  }
}

}  // namespace

double GapOf(const Statement& statement, const ExactResult& exact) {
  if (UsesFullModel(statement)) return exact.model_return - exact.true_return;
  if (UsesModelReward(statement)) return exact.branched_return_hat - exact.true_return;
  return exact.branched_return - exact.true_return;
}

BoundInputs InputsOf(const ExactResult& exact, const Instance& instance) {
  BoundInputs in;
  in.gamma = instance.mdp.gamma;
  in.k = instance.k;
  in.eps_m = exact.eps_m;
  in.eps_pi = exact.eps_pi;
  in.eps_m_prime = exact.eps_m_prime;
  in.eps_r = exact.eps_r;
  in.r_max = exact.r_max;
  return in;
}

DepthAwareInputs DepthInputsOf(const ExactResult& exact, const Instance& instance, DepthErrorKind kind) {
  DepthAwareInputs in;
  in.gamma = instance.mdp.gamma;
  in.k = instance.k;
  in.eps_pi = exact.eps_pi;
  in.eps_m_prime_by_depth = kind == DepthErrorKind::kCumulative ? exact.eps_by_depth : exact.eps_by_step;
  in.kind = kind;
  in.r_max = exact.r_max;
  return in;
}

std::vector<double>& InstanceChecker::StepBounds(Theorem theorem, Form form, const BoundInputs& in,
                                                 long at_least) {
  const Theorem family = StepBoundOf(theorem);
  const size_t i = 2 * static_cast<size_t>(family) + (form == Form::kTight ? 1 : 0);
  std::vector<double>& steps = steps_[i];
  if (!have_steps_[i]) {
    steps.clear();
    have_steps_[i] = true;
  }
  for (long t = static_cast<long>(steps.size()); t < at_least; ++t) {
    steps.push_back(StepL1Bound(family, form, in, t));
  }
  return steps;
}

void InstanceChecker::Check(const Instance& instance, Convention convention,
                            const std::vector<Statement>& statements, const std::vector<Form>& forms,
                            std::vector<CheckRow>* rows) {
  ExactSettings settings;
  settings.convention = convention;
  settings.per_step = std::any_of(forms.begin(), forms.end(),
                                  [](Form f) { return f != Form::kPublished; });
  settings.depth_errors = std::any_of(statements.begin(), statements.end(),
                                      [](const Statement& s) { return s.depth_aware; });
  evaluator_.Evaluate(instance, settings, &exact_);
  const BoundInputs in = InputsOf(exact_, instance);
  steps_.resize(2 * AllTheorems().size());
  have_steps_.assign(2 * AllTheorems().size(), false);
  // Theorems 2/4 and 3/5 evaluate to the same series (same steps, no reward
  // term): each is summed once per form.
  series_done_.clear();
  rows->clear();
  for (const Statement& statement : statements) {
    const double gap = GapOf(statement, exact_);
    const std::vector<double>& l1 = UsesFullModel(statement) ? exact_.l1_full : exact_.l1_branched;
    const long T = static_cast<long>(l1.size());
    for (Form form : forms) {
      if (!HasForm(statement, form)) continue;
      CheckRow row;
      row.statement = statement;
      row.form = form;
      row.gap = gap;
      double series_tail = 0.0;
      const std::vector<double>* steps = nullptr;
      DepthAwareInputs depth;
      if (statement.depth_aware) {
        // Exact (closed-form tail), no truncation to tolerate.
        depth = DepthInputsOf(exact_, instance, statement.kind);
        row.bound = DepthAwareDiscrepancy(form, depth);
      } else if (form == Form::kPublished) {
        row.bound = Discrepancy(statement.theorem, form, in);
      } else {
        const Theorem t = statement.theorem;
        const size_t key = 4 * static_cast<size_t>(StepBoundOf(t)) + 2 * Uses(t).eps_r +
                           (form == Form::kTight ? 1 : 0);
        auto done = std::find_if(series_done_.begin(), series_done_.end(),
                                 [key](const auto& d) { return d.first == key; });
        if (done == series_done_.end()) {
          // The family's per-step bounds are shared by its theorems' series
          // and by the per-step checks below.
          std::vector<double>& family = StepBounds(t, form, in, 0);
          series_done_.emplace_back(key, SeriesDiscrepancy(t, form, in, &family));
          done = series_done_.end() - 1;
        }
        row.bound = done->second.value;
        series_tail = done->second.tail_bound;
        steps = &StepBounds(t, form, in, T);
      }
      // Both returns' omitted tails, their rounding, the series' omitted tail
      // (it only raises the bound) and the bound's own rounding.
      row.tolerance = 2.0 * exact_.tail_bound + 2.0 * exact_.rounding_bound + series_tail +
                      1e-12 * std::fabs(row.bound);
      row.violated = row.gap > row.bound + row.tolerance;
      row.ratio = Ratio(row.gap, row.bound, row.tolerance);
      if (form != Form::kPublished) {
        for (long t = 0; t < T; ++t) {
          const double b = steps ? (*steps)[t] : DepthAwareStepL1Bound(form, depth, t);
          // l1 sums S*A differences of probabilities: rounding far below 1e-12.
          const double tol = 1e-12 * (1.0 + b);
          // Divide only when the ratio can exceed the largest so far.
          if (b <= 0.0 || l1[t] - tol > row.max_step_ratio * b) {
            row.max_step_ratio = std::max(row.max_step_ratio, Ratio(l1[t], b, tol));
          }
          if (l1[t] > b + tol) {
            if (row.step_violations == 0) row.first_step_violation = t;
            ++row.step_violations;
          }
        }
      }
      rows->push_back(row);
    }
  }
}

std::vector<CheckRow> CheckInstance(const Instance& instance, Convention convention,
                                    const std::vector<Statement>& statements,
                                    const std::vector<Form>& forms) {
  InstanceChecker checker;
  std::vector<CheckRow> rows;
  checker.Check(instance, convention, statements, forms, &rows);
  return rows;
}

std::string ToString(Search search) {
  return search == Search::kRandom ? "random" : "adversarial";
}

Search ParseSearch(const std::string& text) {
  if (text == "random") return Search::kRandom;
  if (text == "adversarial") return Search::kAdversarial;
  throw std::invalid_argument("search must be one of random, adversarial; got '" + text + "'");
}

void VerifierSettings::Validate() const {
  if (statements.empty()) throw std::invalid_argument("statements must list at least one theorem");
  if (forms.empty()) throw std::invalid_argument("forms must list at least one form");
  const bool any = std::any_of(statements.begin(), statements.end(), [&](const Statement& s) {
    return std::any_of(forms.begin(), forms.end(), [&](Form f) { return HasForm(s, f); });
  });
  if (!any) {
    throw std::invalid_argument(
        "forms: the depth-aware discrepancy has no published form; ask for series or tight");
  }
  if (instances < 1 || instances > kMaxInstances) {
    throw std::invalid_argument("instances must be in [1, " + std::to_string(kMaxInstances) + "], got " +
                                std::to_string(instances));
  }
  if (!std::isfinite(budget_seconds) || budget_seconds < 0.0 || budget_seconds > kMaxBudgetSeconds) {
    std::ostringstream msg;
    msg << "budget_seconds must be in [0, " << kMaxBudgetSeconds << "], got " << budget_seconds;
    throw std::invalid_argument(msg.str());
  }
  if (patience < 1) {
    throw std::invalid_argument("patience must be >= 1, got " + std::to_string(patience));
  }
  generator.Validate();
}

Verifier::Verifier(VerifierSettings settings) : settings_(std::move(settings)) {
  settings_.Validate();
}

std::vector<SummaryRow> Verifier::Run() {
  return settings_.search == Search::kRandom ? RunRandom() : RunAdversarial();
}

std::vector<SummaryRow> Verifier::RunRandom() {
  std::vector<SummaryRow> summary;
  for (const Statement& t : settings_.statements) {
    for (Form f : settings_.forms) {
      if (!HasForm(t, f)) continue;
      SummaryRow s;
      s.statement = t;
      s.form = f;
      s.convention = settings_.convention;
      summary.push_back(s);
    }
  }
  std::mt19937_64 rng(settings_.seed);
  std::vector<CheckRow> rows;
  for (long i = 0; i < settings_.instances; ++i) {
    const Instance in = GenerateInstance(settings_.generator, rng);
    checker_.Check(in, settings_.convention, settings_.statements, settings_.forms, &rows);
    for (size_t j = 0; j < rows.size(); ++j) Record(in, rows[j], &summary[j]);
  }
  return summary;
}

std::vector<SummaryRow> Verifier::RunAdversarial() {
  using Clock = std::chrono::steady_clock;
  std::vector<SummaryRow> summary;
  std::vector<CheckRow> rows;
  std::uint64_t stream = 0;
  for (const Statement& statement : settings_.statements) {
    std::vector<Form> forms;
    for (Form f : settings_.forms) {
      if (HasForm(statement, f)) forms.push_back(f);
    }
    const size_t F = forms.size();
    // One generator per (statement, form), so a row does not depend on which
    // other rows were asked for (except through the seeds).
    std::vector<std::mt19937_64> rngs;
    std::vector<SummaryRow> rows_here(F);
    for (size_t i = 0; i < F; ++i) {
      rngs.emplace_back(settings_.seed * 1000003ULL + stream++);
      rows_here[i].statement = statement;
      rows_here[i].form = forms[i];
      rows_here[i].convention = settings_.convention;
    }
    const auto evaluate = [&](const Instance& in, size_t i) {
      checker_.Check(in, settings_.convention, {statement}, {forms[i]}, &rows);
      Record(in, rows[0], &rows_here[i]);
      return rows[0].ratio;
    };
    // The best points found so far for any form of this statement. The forms'
    // bounds differ by terms that vanish where the errors do, so a point
    // where one is nearly attained is a good start for the others.
    std::vector<Seed> pool;
    // Two rounds, each form in turn, each restart from the next pool point
    // (else a random one), half of the budget each; the last F - 1
    // evaluations re-check every other form's worst instance, so a form whose
    // bound is the smaller at every instance ends with the larger ratio.
    const long search = std::max(1L, settings_.instances - (static_cast<long>(F) - 1));
    for (int round = 0; round < 2; ++round) {
      for (size_t i = 0; i < F; ++i) {
        SummaryRow& s = rows_here[i];
        std::mt19937_64& rng = rngs[i];
        const long limit = round == 0 ? (search + 1) / 2 : search;
        const Clock::time_point start = Clock::now();
        const auto out_of_budget = [&]() {
          if (s.checked >= limit) return true;
          if (settings_.budget_seconds <= 0.0) return false;
          return std::chrono::duration<double>(Clock::now() - start).count() >= 0.5 * settings_.budget_seconds;
        };
        const std::vector<Seed> seeds = pool;
        size_t next_seed = 0;
        Instance in;
        while (!out_of_budget()) {
          // Restart, then improve locally.
          SearchPoint best = next_seed < seeds.size() ? seeds[next_seed++].point
                                                      : RandomPoint(settings_.generator, rng);
          ToInstance(best, &in);
          double best_ratio = evaluate(in, i);
          double step = 0.5;
          int failures = 0;
          while (failures < settings_.patience && !out_of_budget()) {
            SearchPoint x = best;
            Move(step, rng, &x);
            ToInstance(x, &in);
            const double ratio = evaluate(in, i);
            if (ratio > best_ratio) {
              best = std::move(x);
              best_ratio = ratio;
              step = std::min(3.0, step * 1.3);
              failures = 0;
            } else {
              step = std::max(0.01, step * 0.9);
              ++failures;
            }
          }
          pool.push_back({best_ratio, std::move(best)});
        }
        std::stable_sort(pool.begin(), pool.end(), [](const Seed& a, const Seed& b) { return a.ratio > b.ratio; });
        if (pool.size() > static_cast<size_t>(kSearchSeeds)) pool.resize(kSearchSeeds);
      }
    }
    std::vector<Instance> worst(F);
    for (size_t j = 0; j < F; ++j) worst[j] = rows_here[j].worst;
    for (size_t i = 0; i < F; ++i) {
      for (size_t j = 0; j < F; ++j) {
        if (j != i && rows_here[j].has_worst) evaluate(worst[j], i);
      }
    }
    for (SummaryRow& s : rows_here) summary.push_back(std::move(s));
  }
  return summary;
}

}  // namespace m3po::bounds
