// m3po bounds / m3po choose-k: the theorems' discrepancies and the k they pick,
// for the paper's theorems, MBPO's, and the depth-aware discrepancy.
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "bounds/choose_k.h"
#include "bounds/depth_aware.h"
#include "bounds/statement.h"
#include "bounds/theorems.h"
#include "bounds/trivial_bound.h"
#include "common/number_format.h"
#include "common/text.h"

namespace m3po::apps {
namespace {

namespace b = m3po::bounds;

const char* kTheoremHelp =
    "theorem: 1..7 (the paper), mbpo-4.1, mbpo-4.2, mbpo-4.3 (Janner et al. 2019), depth (Theorem 5 with "
    "the per-depth errors E_j of --eps-by-depth), depth-per-step (the same with per-step errors eps_m'(d))";

// The flags both commands share, and the inputs they fill in.
po::options_description InputOptions(bool with_k) {
  po::options_description d("bound inputs");
  d.add_options()
      ("theorem", po::value<std::string>()->required(), kTheoremHelp)
      ("gamma", po::value<double>()->required(), "discount gamma in [0, 1)");
  if (with_k) {
    d.add_options()("k", po::value<int>(), "branch length k in [1, 10000] (theorems 2-7, mbpo-4.2/4.3, depth, depth-per-step)");
  }
  d.add_options()
      ("eps-m", po::value<double>(), "model error under pi_D, eps_m in [0, 1] (theorems 1, 2, 4, 6, mbpo-4.1/4.2)")
      ("eps-pi", po::value<double>()->required(), "policy shift eps_pi in [0, 1]")
      ("eps-m-prime", po::value<double>(), "model error under the current policy, eps_m' in [0, 1] (theorems 3, 5, 7, mbpo-4.3)")
      ("eps-by-depth", po::value<std::string>(),
       "per-depth model errors, comma-separated, depth 1 first, each in [0, 1], at least k (choose-k: k-max) "
       "of them (depth: E_1,E_2,...; depth-per-step: eps_m'(1),eps_m'(2),...)")
      ("eps-r", po::value<double>(), "reward error eps_r >= 0, in reward units (theorems 6, 7; optional for depth)")
      ("r-max", po::value<double>()->default_value(1.0), "reward bound r_max > 0")
      ("json", po::bool_switch(), "print one JSON object instead of a table");
  return d;
}

std::vector<double> ParseList(const std::string& text) {
  std::vector<double> values;
  for (const std::string& item : common::SplitCommaList(text, "--eps-by-depth")) {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size()) {
      throw std::invalid_argument("--eps-by-depth: '" + item + "' is not a number (expected E1,E2,...)");
    }
    values.push_back(v);
  }
  return values;
}

// Every input a statement can take, read and validated for the one given.
struct Inputs {
  b::Statement statement;
  b::BoundInputs theorem;      // When !statement.depth_aware.
  b::DepthAwareInputs depth;   // When statement.depth_aware.
  double gamma() const { return statement.depth_aware ? depth.gamma : theorem.gamma; }
};

// Reads the inputs a statement needs; a missing one is an error naming its flag.
Inputs ReadInputs(const po::variables_map& vm, bool need_k) {
  Inputs in;
  in.statement = b::ParseStatement(vm["theorem"].as<std::string>());
  const std::string name = b::ToString(in.statement);
  const auto need = [&](const char* flag, bool used) {
    if (used && !vm.count(flag)) {
      throw std::invalid_argument(std::string("--") + flag + " is required for theorem " + name);
    }
  };
  if (in.statement.depth_aware) {
    need("k", need_k);
    need("eps-by-depth", true);
    b::DepthAwareInputs& d = in.depth;
    d.gamma = vm["gamma"].as<double>();
    d.eps_pi = vm["eps-pi"].as<double>();
    d.r_max = vm["r-max"].as<double>();
    d.kind = in.statement.kind;
    d.eps_m_prime_by_depth = ParseList(vm["eps-by-depth"].as<std::string>());
    if (vm.count("k")) d.k = vm["k"].as<int>();
    if (vm.count("eps-r")) d.eps_r = vm["eps-r"].as<double>();
    d.Validate();
    return in;
  }
  const b::TheoremUses uses = b::Uses(in.statement.theorem);
  need("k", need_k && uses.k);
  need("eps-m", uses.eps_m);
  need("eps-m-prime", uses.eps_m_prime);
  need("eps-r", uses.eps_r);
  b::BoundInputs& t = in.theorem;
  t.gamma = vm["gamma"].as<double>();
  t.eps_pi = vm["eps-pi"].as<double>();
  t.r_max = vm["r-max"].as<double>();
  if (vm.count("k")) t.k = vm["k"].as<int>();
  if (vm.count("eps-m")) t.eps_m = vm["eps-m"].as<double>();
  if (vm.count("eps-m-prime")) t.eps_m_prime = vm["eps-m-prime"].as<double>();
  if (vm.count("eps-r")) t.eps_r = vm["eps-r"].as<double>();
  t.Validate();
  return in;
}

double Discrepancy(const Inputs& in, b::Form form) {
  if (in.statement.depth_aware) return b::DepthAwareDiscrepancy(form, in.depth);
  return b::Discrepancy(in.statement.theorem, form, in.theorem);
}

// 2 r_max / (1 - gamma) (+ eps_r / (1 - gamma)): a C at or above it is vacuous.
double Trivial(const Inputs& in) {
  return in.statement.depth_aware ? b::TrivialBound(in.depth) : b::TrivialBound(in.statement.theorem, in.theorem);
}

// Every digit a bound has: the table shows what --json prints.
std::string Num(double x) { return common::FormatNumber(x); }

std::string ProfileText(const std::vector<double>& profile, const char* sep) {
  std::string s;
  for (size_t i = 0; i < profile.size(); ++i) s += (i ? sep : "") + Num(profile[i]);
  return s;
}

void PrintInputs(std::ostream& out, const Inputs& in, bool show_k) {
  if (in.statement.depth_aware) {
    const b::DepthAwareInputs& d = in.depth;
    out << "theorem " << b::ToString(in.statement) << " (Theorem 5, Eq. 28, with per-depth errors; docs/theory.md)\n"
        << "  gamma = " << Num(d.gamma);
    if (show_k) out << ", k = " << d.k;
    const std::string n = std::to_string(d.eps_m_prime_by_depth.size());
    out << ", eps_pi = " << Num(d.eps_pi) << ", "
        << (d.kind == b::DepthErrorKind::kCumulative ? "E_1..E_" + n : "eps_m'(1.." + n + ")") << " = "
        << ProfileText(d.eps_m_prime_by_depth, ", ");
    if (d.eps_r > 0.0) out << ", eps_r = " << Num(d.eps_r);
    out << ", r_max = " << Num(d.r_max) << "\n";
    return;
  }
  const b::BoundInputs& t = in.theorem;
  const b::TheoremUses uses = b::Uses(in.statement.theorem);
  out << "theorem " << b::ToString(in.statement) << " (" << b::EquationOf(in.statement.theorem) << ")\n"
      << "  gamma = " << Num(t.gamma);
  if (show_k && uses.k) out << ", k = " << t.k;
  out << ", eps_pi = " << Num(t.eps_pi);
  if (uses.eps_m) out << ", eps_m = " << Num(t.eps_m);
  if (uses.eps_m_prime) out << ", eps_m' = " << Num(t.eps_m_prime);
  if (uses.eps_r) out << ", eps_r = " << Num(t.eps_r);
  out << ", r_max = " << Num(t.r_max) << "\n";
}

JsonObject InputsJson(const Inputs& in) {
  JsonObject j;
  j.Add("theorem", b::ToString(in.statement)).Add("gamma", in.gamma());
  if (in.statement.depth_aware) {
    const b::DepthAwareInputs& d = in.depth;
    j.Add("eps_pi", d.eps_pi).AddRaw("eps_by_depth", "[" + ProfileText(d.eps_m_prime_by_depth, ", ") + "]");
    if (d.eps_r > 0.0) j.Add("eps_r", d.eps_r);
    j.Add("r_max", d.r_max);
    return j;
  }
  const b::BoundInputs& t = in.theorem;
  const b::TheoremUses uses = b::Uses(in.statement.theorem);
  j.Add("eps_pi", t.eps_pi);
  if (uses.eps_m) j.Add("eps_m", t.eps_m);
  if (uses.eps_m_prime) j.Add("eps_m_prime", t.eps_m_prime);
  if (uses.eps_r) j.Add("eps_r", t.eps_r);
  j.Add("r_max", t.r_max);
  return j;
}

}  // namespace

int RunBounds(const Args& args) {
  po::options_description desc = InputOptions(true);
  desc.add_options()("form", po::value<std::string>(),
                     "published | series | tight (default: every form that can be evaluated, side by side)");
  po::variables_map vm;
  if (!ParseOrHelp(args, desc,
                   "m3po bounds --theorem T --gamma G --k K --eps-pi Y [--eps-m X] [--eps-m-prime Z] "
                   "[--eps-by-depth E1,E2,...] [--eps-r W] [--r-max R] [--form F] [--json]",
                   vm, std::cout)) {
    return 0;
  }
  const Inputs in = ReadInputs(vm, true);
  const int k = in.statement.depth_aware ? in.depth.k : in.theorem.k;
  // The forms asked for, each with its value or the reason it cannot be evaluated.
  std::vector<b::Form> forms = b::AllForms();
  if (vm.count("form")) forms = {b::ParseForm(vm["form"].as<std::string>())};
  std::vector<double> values(forms.size(), 0.0);
  std::vector<std::string> why(forms.size());
  int first = -1;
  for (size_t i = 0; i < forms.size(); ++i) {
    why[i] = b::Unavailable(in.statement, forms[i], in.gamma());
    if (!why[i].empty()) continue;
    values[i] = Discrepancy(in, forms[i]);
    if (first < 0) first = static_cast<int>(i);
  }
  if (first < 0) {
    throw std::invalid_argument("no form of theorem " + b::ToString(in.statement) + " can be evaluated here: " +
                                why[0] + (forms.size() > 1 ? "; " + why.back() : ""));
  }

  const double trivial = Trivial(in);
  if (vm["json"].as<bool>()) {
    JsonObject j = InputsJson(in);
    j.Add("k", k).Add("form", b::ToString(forms[first])).Add("discrepancy", values[first]);
    j.Add("trivial_bound", trivial).Add("vacuous", b::IsVacuous(values[first], trivial));
    if (forms.size() > 1) {
      JsonObject unavailable;
      bool any = false;
      for (size_t i = 0; i < forms.size(); ++i) {
        if (why[i].empty()) {
          j.Add(b::ToString(forms[i]), values[i]);
          j.Add(b::ToString(forms[i]) + "_vacuous", b::IsVacuous(values[i], trivial));
        } else {
          unavailable.Add(b::ToString(forms[i]), why[i]);
          any = true;
        }
      }
      if (any) j.AddRaw("unavailable", unavailable.Str());
    }
    std::cout << j.Str() << "\n";
    return 0;
  }
  PrintInputs(std::cout, in, true);
  std::printf("  trivial bound (2 r_max + eps_r) / (1 - gamma) = %s: a C at or above it is vacuous\n",
              Num(trivial).c_str());
  std::printf("  %-10s %22s\n", "form", "discrepancy C");
  for (size_t i = 0; i < forms.size(); ++i) {
    if (why[i].empty()) {
      std::printf("  %-10s %22s%s\n", b::ToString(forms[i]).c_str(), Num(values[i]).c_str(),
                  b::IsVacuous(values[i], trivial) ? "   vacuous" : "");
    } else {
      std::printf("  %-10s not evaluated: %s\n", b::ToString(forms[i]).c_str(), why[i].c_str());
    }
  }
  return 0;
}

int RunChooseK(const Args& args) {
  po::options_description desc = InputOptions(false);
  desc.add_options()
      ("k-max", po::value<int>()->required(), "largest branch length considered, in [1, 10000] (the scan costs grow as k-max^2)")
      ("form", po::value<std::string>()->default_value("tight"),
       "published | series | tight (tight: the tightest valid form, the only one with interior optima "
       "for theorems 3/5/7)");
  po::variables_map vm;
  if (!ParseOrHelp(args, desc,
                   "m3po choose-k --theorem T --gamma G --eps-pi Y [eps flags] --k-max N "
                   "[--form F] [--json]",
                   vm, std::cout)) {
    return 0;
  }
  const Inputs in = ReadInputs(vm, false);
  const b::Form form = b::ParseForm(vm["form"].as<std::string>());
  const int k_max = vm["k-max"].as<int>();
  const b::KChoice choice = in.statement.depth_aware ? b::ChooseKDepthAware(form, in.depth, k_max)
                                                     : b::ChooseK(in.statement.theorem, form, in.theorem, k_max);

  if (vm["json"].as<bool>()) {
    JsonObject j = InputsJson(in);
    j.Add("form", b::ToString(form)).Add("k_max", k_max).Add("k", choice.k)
        .Add("discrepancy", choice.discrepancy).Add("discrepancy_k1", choice.discrepancy_k1)
        .Add("trivial_bound", choice.trivial).Add("vacuous", choice.vacuous);
    std::cout << j.Str() << "\n";
    return 0;
  }
  PrintInputs(std::cout, in, false);
  std::printf("  form %s, k in [1, %d]\n", b::ToString(form).c_str(), k_max);
  std::printf("  chosen k = %d   C(k) = %s   C(1) = %s\n", choice.k, Num(choice.discrepancy).c_str(),
              Num(choice.discrepancy_k1).c_str());
  std::printf("  trivial bound (2 r_max + eps_r) / (1 - gamma) = %s%s\n", Num(choice.trivial).c_str(),
              choice.vacuous ? ": C(k) is at or above it, vacuous (no k is informative)" : "");
  return 0;
}

}  // namespace m3po::apps
