#include "plots/curves.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "common/csv.h"
#include "common/number_format.h"

namespace m3po::plots {

Metric ParseMetric(const std::string& text) {
  for (Metric m : {Metric::kReturn, Metric::kEpsM, Metric::kEpsPi, Metric::kEpsMPrime, Metric::kSlope, Metric::kK}) {
    if (text == ToString(m)) return m;
  }
  throw std::invalid_argument("metric must be one of return, eps_m, eps_pi, eps_m_prime, slope, k; got '" +
                              text + "'");
}

std::string ToString(Metric metric) {
  switch (metric) {
    case Metric::kReturn: return "return";
    case Metric::kEpsM: return "eps_m";
    case Metric::kEpsPi: return "eps_pi";
    case Metric::kEpsMPrime: return "eps_m_prime";
    case Metric::kSlope: return "slope";
    case Metric::kK: return "k";
  }
  return "?";
}

std::string ColumnOf(Metric metric) { return metric == Metric::kReturn ? "return_mean" : ToString(metric); }

double ValueOf(const ProgressRow& row, Metric metric) {
  switch (metric) {
    case Metric::kReturn: return row.return_mean;
    case Metric::kEpsM: return row.eps_m;
    case Metric::kEpsPi: return row.eps_pi;
    case Metric::kEpsMPrime: return row.eps_m_prime;
    case Metric::kSlope: return row.slope;
    case Metric::kK: return row.k;
  }
  return std::nan("");
}

CurvePoint PointOf(long samples, const std::vector<double>& v) {
  CurvePoint p;
  p.samples = samples;
  p.n = static_cast<int>(v.size());
  double sum = 0.0;
  for (double x : v) sum += x;
  p.mean = sum / p.n;
  double ss = 0.0;
  for (double x : v) ss += (x - p.mean) * (x - p.mean);
  p.std = p.n > 1 ? std::sqrt(ss / (p.n - 1)) : 0.0;
  return p;
}

CurvesData ComputeCurves(const std::vector<std::pair<std::string, std::vector<ProgressRow>>>& runs,
                         Metric metric) {
  using Key = std::pair<std::string, std::string>;  // (algo, env)
  std::map<Key, std::set<long>> seeds;
  std::map<Key, std::map<long, std::vector<double>>> values;        // samples -> measured values
  std::map<std::tuple<std::string, std::string, long, long>, std::string> seen;  // -> file
  for (const auto& [file, rows] : runs) {
    for (const ProgressRow& row : rows) {
      const Key key{row.algo, row.env};
      const auto id = std::make_tuple(row.algo, row.env, row.seed, row.samples);
      const auto [it, inserted] = seen.emplace(id, file);
      if (!inserted) {
        throw std::runtime_error("algo " + row.algo + ", env " + row.env + ", seed " + std::to_string(row.seed) +
                                 ", samples " + std::to_string(row.samples) + " appears twice: in '" + it->second +
                                 "' and '" + file + "'");
      }
      seeds[key].insert(row.seed);
      std::vector<double>& at = values[key][row.samples];
      const double v = ValueOf(row, metric);
      if (!std::isnan(v)) at.push_back(v);  // nan: not measured, skipped (docs/logs.md).
    }
  }
  CurvesData d;
  d.metric = metric;
  for (const auto& [key, by_samples] : values) {
    CurveGroup g;
    g.algo = key.first;
    g.env = key.second;
    g.seeds.assign(seeds[key].begin(), seeds[key].end());
    for (const auto& [samples, v] : by_samples) {
      if (v.empty()) continue;
      g.points.push_back(PointOf(samples, v));
    }
    if (g.points.empty()) {
      d.empty_groups.push_back(g.algo + "/" + g.env);
    } else {
      d.groups.push_back(std::move(g));
    }
  }
  if (d.groups.empty()) {
    throw std::runtime_error("no measured (non-nan) value of column '" + ColumnOf(metric) + "' in the runs");
  }
  return d;
}

Figure CurvesFigure(const CurvesData& d) {
  std::ostringstream csv;
  csv << "algo,env,samples,n,mean,std\n";
  for (size_t g = 0; g < d.groups.size(); ++g) {
    if (g) csv << "\n\n";
    for (const CurvePoint& p : d.groups[g].points) {
      csv << d.groups[g].algo << "," << d.groups[g].env << "," << p.samples << "," << p.n << ","
          << common::FormatNumber(p.mean) << "," << common::FormatNumber(p.std) << "\n";
    }
  }
  // Columns: 1 algo, 2 env, 3 samples, 4 n, 5 mean, 6 std.
  std::ostringstream gp;
  gp << "set title 'mean and standard deviation across seeds'\n"
     << "set xlabel 'samples'\n"
     << "set ylabel '" << ColumnOf(d.metric) << "' noenhanced\n"
     << "set grid\nset key below noenhanced\n"  // long sweep labels: the full width, not the plot's
     << "set style fill transparent solid 0.25 noborder\n"
     << "plot ";
  for (size_t g = 0; g < d.groups.size(); ++g) {
    const CurveGroup& group = d.groups[g];
    const std::string block = "datafile index " + std::to_string(g) + " skip 1";
    gp << (g ? ", \\\n  " : "") << block << " using 3:($5-$6):($5+$6) with filledcurves lc " << g + 1
       << " notitle, \\\n  " << block << " using 3:5 with linespoints pt 7 ps 0.6 lw 2 lc " << g + 1 << " title '"
       << group.algo << " / " << group.env << " (" << group.seeds.size() << " seed"
       << (group.seeds.size() == 1 ? "" : "s") << ")'";
  }
  gp << "\n";
  return Figure{csv.str(), gp.str()};
}

}  // namespace m3po::plots
