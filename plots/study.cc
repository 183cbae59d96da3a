#include "plots/study.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/csv.h"
#include "common/file_io.h"
#include "common/number_format.h"

namespace m3po::plots {
namespace {

// The value and standard-error columns of a metric.
std::pair<std::string, std::string> ColumnsOf(StudyMetric m) {
  switch (m) {
    case StudyMetric::kEpsM: return {"eps_m", "eps_m_std_error"};
    case StudyMetric::kEpsMPrime: return {"eps_m_prime", "eps_m_prime_std_error"};
    case StudyMetric::kEpsPi: return {"eps_pi", "eps_pi_std_error"};
  }
  return {"?", "?"};
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

StudyMetric ParseStudyMetric(const std::string& text) {
  for (StudyMetric m : {StudyMetric::kEpsM, StudyMetric::kEpsMPrime, StudyMetric::kEpsPi}) {
    if (text == ToString(m)) return m;
  }
  throw std::invalid_argument("--metric must be one of eps_m, eps_m_prime, eps_pi; got '" + text + "'");
}

std::string ToString(StudyMetric m) { return ColumnsOf(m).first; }

void StudySelection::Validate() const {
  if (metric == StudyMetric::kEpsPi) {
    if (units != "pre-tanh" && units != "action-cell") {
      throw std::invalid_argument("--units must be pre-tanh or action-cell for eps_pi, got '" + units + "'");
    }
    if (aggregation != "joint") {
      throw std::invalid_argument("--aggregation must be joint for eps_pi, got '" + aggregation + "'");
    }
    return;
  }
  if (units != "target" && units != "std") {
    throw std::invalid_argument("--units must be target or std for " + ToString(metric) + ", got '" + units + "'");
  }
  if (aggregation != "joint" && aggregation != "per-dim") {
    throw std::invalid_argument("--aggregation must be joint or per-dim, got '" + aggregation + "'");
  }
}

std::vector<StudyPoint> ReadStudyLog(const std::string& path, const StudySelection& selection) {
  selection.Validate();
  const common::CsvTable t = common::ReadCsv(path);
  const auto [value_name, se_name] = ColumnsOf(selection.metric);
  const int samples = t.Column("samples"), resolution = t.Column("resolution"), units = t.Column("units");
  const int aggregation = t.Column("aggregation"), value = t.Column(value_name), se = t.Column(se_name);
  std::vector<StudyPoint> out;
  for (int r = 0; r < static_cast<int>(t.rows.size()); ++r) {
    if (t.rows[r][units] != selection.units || t.rows[r][aggregation] != selection.aggregation) continue;
    const std::string where = path + ":" + std::to_string(t.line_numbers[r]) + ": ";
    StudyPoint p;
    const double n = t.Number(r, samples);
    if (!(n >= 0 && n == std::floor(n))) throw std::runtime_error(where + "samples is not a count");
    p.samples = static_cast<long>(n);
    p.resolution = t.Number(r, resolution);
    if (!(p.resolution > 0)) throw std::runtime_error(where + "resolution is not positive");
    p.value = t.Number(r, value);
    p.std_error = t.Number(r, se);
    if (!std::isnan(p.value) && !(p.value >= 0 && p.value <= 1)) {
      throw std::runtime_error(where + value_name + " " + common::FormatNumber(p.value) + " is outside [0, 1]");
    }
    out.push_back(p);
  }
  return out;
}

StudyData ComputeStudy(const std::vector<std::pair<std::string, std::vector<StudyPoint>>>& runs,
                       const StudySelection& selection) {
  // resolution -> samples -> values across runs; resolution -> per-run series in file order.
  std::map<double, std::map<long, std::vector<double>>> at;
  std::map<double, std::vector<std::vector<StudyPoint>>> series;
  for (const auto& run : runs) {
    std::map<double, std::vector<StudyPoint>> own;
    for (const StudyPoint& p : run.second) {
      if (std::isnan(p.value)) continue;
      at[p.resolution][p.samples].push_back(p.value);
      own[p.resolution].push_back(p);
    }
    for (auto& [s, v] : own) series[s].push_back(std::move(v));
  }
  if (at.empty()) {
    throw std::runtime_error("no measured " + ToString(selection.metric) + " with units " + selection.units +
                             " and aggregation " + selection.aggregation + " in the runs");
  }
  StudyData d;
  d.selection = selection;
  for (const auto& [s, by_samples] : at) {
    d.resolutions.push_back(s);
    std::vector<CurvePoint> curve;
    for (const auto& [samples, v] : by_samples) curve.push_back(PointOf(samples, v));
    d.curves.push_back(std::move(curve));
    StudySummary m;
    m.resolution = s;
    std::vector<double> values, errors, moves;
    for (const std::vector<StudyPoint>& run : series[s]) {
      ++m.runs;
      for (size_t i = 0; i < run.size(); ++i) {
        values.push_back(run[i].value);
        if (!std::isnan(run[i].std_error)) errors.push_back(run[i].std_error);
        if (i > 0) moves.push_back(std::fabs(run[i].value - run[i - 1].value));
      }
    }
    m.epochs = static_cast<int>(values.size());
    m.mean = Mean(values);
    if (errors.empty()) {
      m.median_std_error = std::nan("");
    } else {
      std::sort(errors.begin(), errors.end());
      const size_t h = errors.size() / 2;
      m.median_std_error = errors.size() % 2 ? errors[h] : 0.5 * (errors[h - 1] + errors[h]);
    }
    m.mean_move = moves.empty() ? std::nan("") : Mean(moves);
    m.share_inside = static_cast<double>(std::count_if(values.begin(), values.end(),
                                                       [](double x) { return x > 0.05 && x < 0.95; })) /
                     static_cast<double>(values.size());
    d.summaries.push_back(m);
  }
  return d;
}

Figure StudyFigure(const StudyData& d) {
  std::ostringstream csv;
  csv << "resolution,samples,n,mean,std\n";
  for (size_t i = 0; i < d.resolutions.size(); ++i) {
    if (i) csv << "\n\n";
    for (const CurvePoint& p : d.curves[i]) {
      csv << common::FormatNumber(d.resolutions[i]) << "," << p.samples << "," << p.n << ","
          << common::FormatNumber(p.mean) << "," << common::FormatNumber(p.std) << "\n";
    }
  }
  const StudySelection& s = d.selection;
  std::ostringstream gp;
  gp << "set title '" << ToString(s.metric) << " at each resolution s (units " << s.units << ", " << s.aggregation
     << "; mean across runs)' noenhanced\n"
     << "set xlabel 'samples'\nset ylabel '" << ToString(s.metric) << "' noenhanced\n"
     << "set yrange [0:1.02]\nset grid\nset key below noenhanced\n"
     << "set arrow from graph 0, first 0.05 to graph 1, first 0.05 nohead dt 2 lc rgb 'gray40'\n"
     << "set arrow from graph 0, first 0.95 to graph 1, first 0.95 nohead dt 2 lc rgb 'gray40'\n"
     << "plot ";
  for (size_t i = 0; i < d.resolutions.size(); ++i) {
    gp << (i ? ", \\\n  " : "") << "datafile index " << i << " skip 1 using 2:4 with linespoints pt 7 ps 0.5 lw 2 lc "
       << i + 1 << " title 's = " << common::FormatNumber(d.resolutions[i]) << "'";
  }
  gp << "\n";
  return Figure{csv.str(), gp.str()};
}

}  // namespace m3po::plots
