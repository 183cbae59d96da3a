// m3po plot contour|bound|compare|curves|study: figures from the bounds module and
// from training logs (docs/plots.md). Parsing and printing only; plots/ draws.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "apps/cli.h"
#include "bounds/theorems.h"
#include "plots/bound_plot.h"
#include "plots/compare.h"
#include "plots/contour.h"
#include "plots/curves.h"
#include "plots/progress_log.h"
#include "plots/render.h"
#include "plots/scale.h"
#include "plots/study.h"
#include "common/number_format.h"
#include "common/text.h"

namespace m3po::apps {
namespace {

namespace b = m3po::bounds;
namespace p = m3po::plots;

const char* kUsage =
    "m3po plot contour|bound|compare|curves|study [options]     m3po plot <what> --help for its options";

std::string Num(double x) { return common::FormatNumber(x); }

// --out, --width, --height, --gnuplot.
po::options_description OutputOptions(int width, int height) {
  po::options_description d("output");
  d.add_options()
      ("out", po::value<std::string>()->required(),
       "image FILE.png or FILE.svg; FILE.csv (the data) and FILE.gp (the gnuplot script) are written beside it")
      ("width", po::value<int>()->default_value(width), "image width in pixels, [100, 10000]")
      ("height", po::value<int>()->default_value(height), "image height in pixels, [100, 10000]")
      ("gnuplot", po::value<std::string>()->default_value("gnuplot"), "gnuplot executable (name on PATH, or a path)");
  return d;
}

p::RenderSettings ReadRender(const po::variables_map& vm) {
  p::RenderSettings s;
  s.width = vm["width"].as<int>();
  s.height = vm["height"].as<int>();
  s.gnuplot = vm["gnuplot"].as<std::string>();
  p::CheckRenderTarget(vm["out"].as<std::string>(), s);  // A bad --out fails before any output.
  return s;
}

// Values given as repeated flags and/or comma lists: --gamma 0.9,0.99 --gamma 0.999.
std::vector<std::string> SplitList(const std::vector<std::string>& given, const std::string& flag) {
  std::vector<std::string> items;
  for (const std::string& g : given) {
    for (std::string& item : common::SplitCommaList(g, flag)) items.push_back(std::move(item));
  }
  return items;
}

std::vector<double> ParseGammas(const std::vector<std::string>& given) {
  std::vector<double> gammas;
  for (const std::string& item : SplitList(given, "--gamma")) {
    size_t used = 0;
    double g = 0.0;
    try {
      g = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size()) throw std::invalid_argument("gamma: '" + item + "' is not a number");
    gammas.push_back(g);
  }
  if (gammas.empty()) throw std::invalid_argument("gamma: at least one value is needed");
  return gammas;
}

std::vector<b::Form> ParseForms(const std::string& text) {
  if (text == "all") return b::AllForms();
  std::vector<b::Form> forms;
  for (const std::string& item : SplitList({text}, "--form")) forms.push_back(b::ParseForm(item));
  return forms;
}

std::string Join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + Num(x);
  return s;
}

void PrintWritten(const p::Rendered& r) {
  std::cout << "  wrote " << r.image << "\n  wrote " << r.data << "\n  wrote " << r.script << "\n";
  if (!r.messages.empty()) std::cerr << "gnuplot said:\n" << r.messages;
}

std::pair<double, double> Range(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {*lo, *hi};
}

void PrintRange(double lo, double hi) {
  std::cout << "  C in [" << Num(lo) << ", " << Num(hi) << "]"
            << (p::SpansDecades(lo, hi) ? " (log scale)" : " (linear scale)") << "\n";
}

int RunContour(const Args& args) {
  po::options_description desc("m3po plot contour");
  desc.add_options()
      ("theorem", po::value<std::string>()->required(), "2..7, mbpo-4.2 or mbpo-4.3 (a theorem whose C depends on k)")
      ("form", po::value<std::string>()->default_value("published"),
       "published | series | tight (Figure 5 draws the published closed forms)")
      ("gamma", po::value<std::vector<std::string>>()->multitoken(),
       "discount(s) in [0, 1); default 0.9, or 0.9,0.99,0.999 with --panel")
      ("panel", po::bool_switch(), "one panel per gamma side by side (the paper's Figure 5 layout)")
      ("k-max", po::value<int>()->default_value(50), "k = 1..k_max on the vertical axis, [2, 1000]")
      ("eps-steps", po::value<int>()->default_value(101), "eps grid points over [0, 1], [2, 10001]")
      ("eps-pi-rule", po::value<std::string>()->default_value("complement"),
       "complement (eps_pi = 1 - eps, Figure 5) or fixed:X")
      ("eps-r", po::value<double>()->default_value(0.0), "reward error eps_r >= 0 (theorems 6, 7)")
      ("r-max", po::value<double>()->default_value(1.0), "reward bound r_max > 0");
  desc.add(OutputOptions(800, 600));
  po::variables_map vm;
  if (!ParseOrHelp(args, desc,
                   "m3po plot contour --theorem T [--form F] [--gamma G...] [--panel] [--k-max 50] "
                   "[--eps-steps 101] [--eps-pi-rule complement|fixed:X] --out FILE.png|FILE.svg",
                   vm, std::cout)) {
    return 0;
  }
  p::ContourSettings s;
  s.theorem = b::ParseTheorem(vm["theorem"].as<std::string>());
  s.form = b::ParseForm(vm["form"].as<std::string>());
  const bool panel = vm["panel"].as<bool>();
  if (vm.count("gamma")) {
    s.gammas = ParseGammas(vm["gamma"].as<std::vector<std::string>>());
  } else {
    s.gammas = panel ? std::vector<double>{0.9, 0.99, 0.999} : std::vector<double>{0.9};
  }
  if (!panel && s.gammas.size() > 1) throw std::invalid_argument("several gamma values need --panel");
  s.k_max = vm["k-max"].as<int>();
  s.eps_steps = vm["eps-steps"].as<int>();
  s.eps_pi_rule = p::ParseEpsPiRule(vm["eps-pi-rule"].as<std::string>());
  s.eps_r = vm["eps-r"].as<double>();
  s.r_max = vm["r-max"].as<double>();
  s.Validate();
  p::RenderSettings render = ReadRender(vm);
  // Panels side by side: widen the default canvas rather than squeeze them.
  if (s.gammas.size() > 1 && vm["width"].defaulted()) render.width = 500 * static_cast<int>(s.gammas.size());
  if (s.gammas.size() > 1 && vm["height"].defaulted()) render.height = 450;

  const std::string eps_name = p::EpsName(s.theorem);
  std::cout << "plot contour: theorem " << b::ToString(s.theorem) << " (" << b::EquationOf(s.theorem) << "), form "
            << b::ToString(s.form) << ", gamma " << Join(s.gammas) << ", k = 1.." << s.k_max << ", " << eps_name
            << " in [0, 1] (" << s.eps_steps << " steps), eps_pi rule " << s.eps_pi_rule.ToString();
  if (b::Uses(s.theorem).eps_r) std::cout << ", eps_r = " << Num(s.eps_r);
  std::cout << ", r_max = " << Num(s.r_max) << ", " << render.width << "x" << render.height << "\n";

  const p::ContourData data = p::ComputeContour(s);
  for (const p::ContourPanel& panel_data : data.panels) {
    const auto [plo, phi] = Range(panel_data.c);
    const auto [kmin, kmax] = std::minmax_element(panel_data.argmin_k.begin(), panel_data.argmin_k.end());
    std::cout << "  gamma " << Num(panel_data.gamma) << ": C in [" << Num(plo) << ", " << Num(phi)
              << "] (" << (p::SpansDecades(plo, phi) ? "log" : "linear") << " colour scale), argmin k from " << *kmin
              << " to " << *kmax << "\n";
  }
  PrintWritten(p::Render(p::ContourFigure(data), vm["out"].as<std::string>(), render));
  return 0;
}

int RunBound(const Args& args) {
  po::options_description desc("m3po plot bound");
  desc.add_options()
      ("theorem", po::value<std::string>()->default_value("1"), "any theorem (default 1, the paper's Figure 9)")
      ("form", po::value<std::string>()->default_value("published"), "published | series | tight | all, or a comma list")
      ("gamma", po::value<std::vector<std::string>>()->multitoken(), "discount(s) in [0, 1), one curve each; default 0.9,0.99,0.999")
      ("k", po::value<int>()->default_value(1), "branch length k >= 1 (theorems that use it)")
      ("eps-steps", po::value<int>()->default_value(101), "eps grid points over [0, 1], [2, 10001]")
      ("eps-pi-rule", po::value<std::string>()->default_value("complement"),
       "complement (eps_pi = 1 - eps, Figure 9) or fixed:X")
      ("eps-r", po::value<double>()->default_value(0.0), "reward error eps_r >= 0 (theorems 6, 7)")
      ("r-max", po::value<double>()->default_value(1.0), "reward bound r_max > 0");
  desc.add(OutputOptions(800, 500));
  po::variables_map vm;
  if (!ParseOrHelp(args, desc,
                   "m3po plot bound [--theorem 1] [--form F|all] [--gamma G...] [--k K] [--eps-steps 101] "
                   "[--eps-pi-rule complement|fixed:X] --out FILE.png|FILE.svg",
                   vm, std::cout)) {
    return 0;
  }
  p::BoundPlotSettings s;
  s.theorem = b::ParseTheorem(vm["theorem"].as<std::string>());
  s.forms = ParseForms(vm["form"].as<std::string>());
  if (vm.count("gamma")) s.gammas = ParseGammas(vm["gamma"].as<std::vector<std::string>>());
  s.k = vm["k"].as<int>();
  s.eps_steps = vm["eps-steps"].as<int>();
  s.eps_pi_rule = p::ParseEpsPiRule(vm["eps-pi-rule"].as<std::string>());
  s.eps_r = vm["eps-r"].as<double>();
  s.r_max = vm["r-max"].as<double>();
  s.Validate();
  const p::RenderSettings render = ReadRender(vm);

  std::cout << "plot bound: theorem " << b::ToString(s.theorem) << " (" << b::EquationOf(s.theorem) << "), forms";
  for (b::Form f : s.forms) std::cout << " " << b::ToString(f);
  std::cout << ", gamma " << Join(s.gammas);
  if (b::Uses(s.theorem).k) std::cout << ", k = " << s.k;
  std::cout << ", " << p::EpsName(s.theorem) << " in [0, 1] (" << s.eps_steps << " steps), eps_pi rule "
            << s.eps_pi_rule.ToString() << ", r_max = " << Num(s.r_max) << "\n";
  const p::BoundPlotData data = p::ComputeBoundPlot(s);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const p::BoundCurve& c : data.curves) {
    const auto [clo, chi] = Range(c.c);
    lo = std::min(lo, clo);
    hi = std::max(hi, chi);
  }
  PrintRange(lo, hi);
  PrintWritten(p::Render(p::BoundPlotFigure(data), vm["out"].as<std::string>(), render));
  return 0;
}

int RunCompare(const Args& args) {
  po::options_description desc("m3po plot compare");
  desc.add_options()
      ("theorem", po::value<std::string>()->required(), "1..7, mbpo-4.1, mbpo-4.2, mbpo-4.3")
      ("gamma", po::value<double>()->required(), "discount gamma in [0, 1)")
      ("eps-pi", po::value<double>()->required(), "policy shift eps_pi in [0, 1]")
      ("eps-m", po::value<double>(), "eps_m in [0, 1] (theorems 1, 2, 4, 6, mbpo-4.1/4.2)")
      ("eps-m-prime", po::value<double>(), "eps_m' in [0, 1] (theorems 3, 5, 7, mbpo-4.3)")
      ("eps-r", po::value<double>(), "eps_r >= 0 (theorems 6, 7)")
      ("r-max", po::value<double>()->default_value(1.0), "reward bound r_max > 0")
      ("k-max", po::value<int>()->default_value(50), "k = 1..k_max on the horizontal axis, [1, 1000]")
      ("form", po::value<std::string>()->default_value("all"), "forms to draw: all, or a comma list");
  desc.add(OutputOptions(800, 500));
  po::variables_map vm;
  if (!ParseOrHelp(args, desc,
                   "m3po plot compare --theorem T --gamma G --eps-pi Y [--eps-m X] [--eps-m-prime Z] "
                   "[--eps-r W] [--k-max 50] --out FILE.png|FILE.svg",
                   vm, std::cout)) {
    return 0;
  }
  p::CompareSettings s;
  s.theorem = b::ParseTheorem(vm["theorem"].as<std::string>());
  const b::TheoremUses uses = b::Uses(s.theorem);
  const auto need = [&](const char* flag, bool used) {
    if (used && !vm.count(flag)) {
      throw std::invalid_argument(std::string("--") + flag + " is required for theorem " + b::ToString(s.theorem));
    }
  };
  need("eps-m", uses.eps_m);
  need("eps-m-prime", uses.eps_m_prime);
  need("eps-r", uses.eps_r);
  s.inputs.gamma = vm["gamma"].as<double>();
  s.inputs.eps_pi = vm["eps-pi"].as<double>();
  s.inputs.r_max = vm["r-max"].as<double>();
  if (vm.count("eps-m")) s.inputs.eps_m = vm["eps-m"].as<double>();
  if (vm.count("eps-m-prime")) s.inputs.eps_m_prime = vm["eps-m-prime"].as<double>();
  if (vm.count("eps-r")) s.inputs.eps_r = vm["eps-r"].as<double>();
  s.k_max = vm["k-max"].as<int>();
  s.forms = ParseForms(vm["form"].as<std::string>());
  s.Validate();
  const p::RenderSettings render = ReadRender(vm);

  std::cout << "plot compare: theorem " << b::ToString(s.theorem) << " (" << b::EquationOf(s.theorem)
            << "), gamma = " << Num(s.inputs.gamma) << ", eps_pi = " << Num(s.inputs.eps_pi);
  if (uses.eps_m) std::cout << ", eps_m = " << Num(s.inputs.eps_m);
  if (uses.eps_m_prime) std::cout << ", eps_m' = " << Num(s.inputs.eps_m_prime);
  if (uses.eps_r) std::cout << ", eps_r = " << Num(s.inputs.eps_r);
  std::cout << ", r_max = " << Num(s.inputs.r_max) << ", k = 1.." << s.k_max << "\n";
  const p::CompareData data = p::ComputeCompare(s);
  for (size_t f = 0; f < s.forms.size(); ++f) {
    const std::vector<double>& c = data.c[f];
    const size_t best = std::min_element(c.begin(), c.end()) - c.begin();
    std::cout << "  " << b::ToString(s.forms[f]) << ": C(1) = " << Num(c.front()) << ", C(" << s.k_max
              << ") = " << Num(c.back()) << ", min C = " << Num(c[best]) << " at k = " << best + 1 << "\n";
  }
  PrintWritten(p::Render(p::CompareFigure(data), vm["out"].as<std::string>(), render));
  return 0;
}

int RunCurves(const Args& args) {
  po::options_description desc("m3po plot curves");
  desc.add_options()
      ("runs", po::value<std::vector<std::string>>()->multitoken()->required(),
       "run folders (each holds progress.csv, docs/logs.md) or .csv files; LABEL=DIR names the curve "
       "(runs with one label are its seeds; default: the algo), e.g. to compare runs of one algo "
       "from different sweeps")
      ("metric", po::value<std::string>()->default_value("return"),
       "return | eps_m | eps_pi | eps_m_prime | slope | k");
  desc.add(OutputOptions(900, 500));
  po::variables_map vm;
  if (!ParseOrHelp(args, desc, "m3po plot curves --runs DIR... [--metric return] --out FILE.png|FILE.svg", vm,
                   std::cout)) {
    return 0;
  }
  const p::Metric metric = p::ParseMetric(vm["metric"].as<std::string>());
  const p::RenderSettings render = ReadRender(vm);
  std::vector<std::pair<std::string, std::vector<p::ProgressRow>>> runs;
  for (const std::string& run : vm["runs"].as<std::vector<std::string>>()) {
    // LABEL=DIR: a label has no '/', so a path that merely contains '=' stays a path.
    const size_t eq = run.find('=');
    const bool labelled = eq != std::string::npos && run.find('/') > eq;
    if (labelled && (eq == 0 || eq + 1 == run.size())) {
      throw std::invalid_argument("--runs '" + run + "': LABEL=DIR needs both a label and a folder");
    }
    if (labelled && run.find_first_of(",\"") < eq) {
      throw std::invalid_argument("--runs '" + run + "': a label may not contain ',' or '\"' (it is a CSV field)");
    }
    const std::string path = p::ProgressPath(labelled ? run.substr(eq + 1) : run);
    std::vector<p::ProgressRow> rows = p::ReadProgressLog(path);
    if (labelled) {
      for (p::ProgressRow& r : rows) r.algo = run.substr(0, eq);
    }
    runs.emplace_back(path, std::move(rows));
  }
  std::cout << "plot curves: metric " << p::ToString(metric) << " (column " << p::ColumnOf(metric) << "), "
            << runs.size() << " run" << (runs.size() == 1 ? "" : "s") << "\n";
  const p::CurvesData data = p::ComputeCurves(runs, metric);
  for (const p::CurveGroup& g : data.groups) {
    std::cout << "  " << g.algo << " / " << g.env << ": " << g.seeds.size() << " seed"
              << (g.seeds.size() == 1 ? "" : "s") << ", " << g.points.size() << " points, samples "
              << g.points.front().samples << ".." << g.points.back().samples << "\n";
  }
  for (const std::string& empty : data.empty_groups) {
    std::cout << "  " << empty << ": no measured " << p::ColumnOf(metric) << " (all nan), not drawn\n";
  }
  PrintWritten(p::Render(p::CurvesFigure(data), vm["out"].as<std::string>(), render));
  return 0;
}

int RunStudy(const Args& args) {
  po::options_description desc("m3po plot study");
  desc.add_options()
      ("runs", po::value<std::vector<std::string>>()->multitoken()->required(),
       "run folders (each holds estimates-study.csv, docs/logs.md) or .csv files; runs are pooled (seeds)")
      ("metric", po::value<std::string>()->default_value("eps_m"), "eps_m | eps_m_prime | eps_pi")
      ("units", po::value<std::string>(), "target | std (model errors; default std) | pre-tanh (eps_pi, its default) | action-cell (eps_pi)")
      ("aggregation", po::value<std::string>()->default_value("joint"), "joint | per-dim (model errors only)");
  desc.add(OutputOptions(900, 500));
  po::variables_map vm;
  if (!ParseOrHelp(args, desc, "m3po plot study --runs DIR... [--metric eps_m] [--units std] --out FILE.png|FILE.svg",
                   vm, std::cout)) {
    return 0;
  }
  p::StudySelection sel;
  sel.metric = p::ParseStudyMetric(vm["metric"].as<std::string>());
  sel.units = vm.count("units") ? vm["units"].as<std::string>()
                                : (sel.metric == p::StudyMetric::kEpsPi ? "pre-tanh" : "std");
  sel.aggregation = vm["aggregation"].as<std::string>();
  sel.Validate();
  const p::RenderSettings render = ReadRender(vm);
  std::vector<std::pair<std::string, std::vector<p::StudyPoint>>> runs;
  for (const std::string& run : vm["runs"].as<std::vector<std::string>>()) {
    const std::string path = p::RunFilePath(run, "estimates-study.csv");
    runs.emplace_back(path, p::ReadStudyLog(path, sel));
  }
  const p::StudyData data = p::ComputeStudy(runs, sel);
  std::cout << "plot study: " << p::ToString(sel.metric) << ", units " << sel.units << ", " << sel.aggregation << ", "
            << runs.size() << " run" << (runs.size() == 1 ? "" : "s") << "\n"
            << "  resolution  runs  epochs    mean  median_se  mean_move  move/se  inside(0.05,0.95)\n";
  for (const p::StudySummary& m : data.summaries) {
    std::printf("  %10s  %4d  %6d  %6.4f  %9.2e  %9.2e  %7.2f  %5.0f%%\n", Num(m.resolution).c_str(), m.runs,
                m.epochs, m.mean, m.median_std_error, m.mean_move, m.mean_move / m.median_std_error,
                100.0 * m.share_inside);
  }
  PrintWritten(p::Render(p::StudyFigure(data), vm["out"].as<std::string>(), render));
  return 0;
}

}  // namespace

int RunPlot(const Args& args) {
  static const std::vector<Command> kActions = {
      {"contour", "C over k and eps_m (or eps_m') with the argmin-k curve (the paper's Figure 5)", RunContour},
      {"bound", "C against eps_m with eps_pi = 1 - eps_m (the paper's Figure 9)", RunBound},
      {"compare", "the published, series and tight forms of a theorem against k", RunCompare},
      {"curves", "mean and std across seeds of a metric against samples, from progress.csv logs", RunCurves},
      {"study", "an estimate at every resolution of the estimator study, from estimates-study.csv logs", RunStudy},
  };
  return RunAction("plot", kUsage, kActions, args);
}

}  // namespace m3po::apps
