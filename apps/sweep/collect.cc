#include "apps/sweep/collect.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "apps/sweep/run_status.h"
#include "common/csv.h"
#include "common/number_format.h"
#include "plots/curves.h"
#include "plots/progress_log.h"
#include "common/file_io.h"

namespace m3po::sweep {

namespace fs = std::filesystem;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kSummaryFile = "summary.csv";

// The k_schedule column: "none" for pearl, ',' as '/' (the CSVs have no quoting).
std::string KColumn(const Run& run) {
  std::string k = run.k_schedule.empty() ? "none" : run.k_schedule;
  std::replace(k.begin(), k.end(), ',', '/');
  return k;
}

// Mean and sample standard deviation (nan for one value). A nan value makes
// both nan: returns are always measured, so a nan one must show, not vanish.
std::pair<double, double> MeanAndStd(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return {mean, kNan};
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / static_cast<double>(values.size() - 1))};
}

// The mean of the measured (not nan) values; nan when none is (every eps_* of pearl).
double NanMean(const std::vector<double>& values) {
  double sum = 0.0;
  int n = 0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++n;
  }
  return n ? sum / n : kNan;
}

// The largest samples value at which every run has a row; -1 when there is none.
long CommonSamples(const std::vector<const RunRows*>& group) {
  std::set<long> common;
  for (const plots::ProgressRow& r : group.front()->rows) common.insert(r.samples);
  for (const RunRows* run : group) {
    std::set<long> here;
    for (const plots::ProgressRow& r : run->rows) {
      if (common.count(r.samples)) here.insert(r.samples);
    }
    common = std::move(here);
  }
  return common.empty() ? -1 : *common.rbegin();
}

// The run's last row at samples (a file may repeat a samples value; the last row is the latest word).
size_t LastRowAt(const std::vector<plots::ProgressRow>& rows, long samples) {
  size_t at = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].samples == samples) at = i;
  }
  return at;
}

// return_mean averaged over row `at` and the `last` - 1 evaluations before it,
// each the last row of its samples value (walking back, the first row with
// fewer samples than the one taken before), or over as many as there are.
double LastReturns(const std::vector<plots::ProgressRow>& rows, size_t at, int last) {
  double sum = rows[at].return_mean;
  int n = 1;
  long samples = rows[at].samples;
  for (size_t i = at; i-- > 0 && n < last;) {
    if (rows[i].samples >= samples) continue;
    sum += rows[i].return_mean;
    samples = rows[i].samples;
    ++n;
  }
  return sum / n;
}

SummaryRow SummariseGroup(const std::vector<const RunRows*>& group, long samples,
                          const std::vector<plots::Metric>& metrics, int last) {
  SummaryRow s;
  s.env = group.front()->run.env;
  s.algo = group.front()->run.algo;
  s.k_schedule = KColumn(group.front()->run);
  s.samples = samples;
  s.n = static_cast<int>(group.size());
  std::vector<double> finals, lasts;
  std::vector<std::vector<double>> metric_values(metrics.size());
  for (const RunRows* run : group) {
    const size_t at = LastRowAt(run->rows, samples);
    finals.push_back(run->rows[at].return_mean);
    lasts.push_back(LastReturns(run->rows, at, last));
    for (size_t m = 0; m < metrics.size(); ++m) metric_values[m].push_back(plots::ValueOf(run->rows[at], metrics[m]));
  }
  std::tie(s.final_mean, s.final_std) = MeanAndStd(finals);
  std::tie(s.last_mean, s.last_std) = MeanAndStd(lasts);
  for (const std::vector<double>& values : metric_values) s.metric_means.push_back(NanMean(values));
  return s;
}

// out_dir/summary.csv, every digit kept; returns its path.
std::string WriteSummary(const Summary& summary, const std::string& out_dir) {
  std::ostringstream csv;
  for (const std::vector<std::string>& row : SummaryCells(summary, common::FormatNumber)) {
    for (size_t i = 0; i < row.size(); ++i) csv << (i ? "," : "") << row[i];
    csv << "\n";
  }
  const std::string path = (fs::path(out_dir) / kSummaryFile).string();
  common::WriteFileAtomically(path, csv.str());
  return path;
}

}  // namespace

void CollectSettings::Validate() const {
  if (out_dir.empty()) throw std::invalid_argument("out: a folder is required");
  render.Validate();
}

std::string CurveLabel(const SweepFile& sweep, const Run& run) {
  if (sweep.k_schedules.size() < 2 || run.k_schedule.empty()) return run.algo;
  std::string k = run.k_schedule;
  std::replace(k.begin(), k.end(), ',', '/');
  return run.algo + " " + k;
}

Summary SummariseFinalResults(const std::vector<RunRows>& runs, const std::vector<std::string>& metrics,
                              int last) {
  if (last < 1) throw std::invalid_argument("last: " + std::to_string(last) + " evaluations, expected at least 1");
  Summary summary;
  summary.last = last;
  std::vector<plots::Metric> parsed;
  for (const std::string& m : metrics) {
    const plots::Metric metric = plots::ParseMetric(m);
    if (metric == plots::Metric::kReturn) continue;
    summary.metrics.push_back(m);
    parsed.push_back(metric);
  }
  // The groups in order of their first runs: the grid's order.
  std::vector<std::vector<const RunRows*>> groups;
  std::map<std::tuple<std::string, std::string, std::string>, size_t> group_of;
  for (const RunRows& r : runs) {
    const auto key = std::make_tuple(r.run.env, r.run.algo, r.run.k_schedule);
    const auto [it, added] = group_of.emplace(key, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(&r);
  }
  for (const std::vector<const RunRows*>& group : groups) {
    const long samples = CommonSamples(group);
    if (samples < 0) {
      const Run& first = group.front()->run;
      summary.notes.push_back("summary: " + first.env + " " + first.algo + " " + KColumn(first) + ": its " +
                              std::to_string(group.size()) + " runs share no samples value; left out");
      continue;
    }
    summary.groups.push_back(SummariseGroup(group, samples, parsed, last));
  }
  return summary;
}

std::vector<std::vector<std::string>> SummaryCells(const Summary& summary,
                                                   const std::function<std::string(double)>& number) {
  const std::string last = "last" + std::to_string(summary.last);
  std::vector<std::vector<std::string>> cells = {
      {"env", "algo", "k_schedule", "samples", "n", "final_mean", "final_std", last + "_mean", last + "_std"}};
  for (const std::string& m : summary.metrics) cells[0].push_back(m + "_mean");
  for (const SummaryRow& g : summary.groups) {
    cells.push_back({g.env, g.algo, g.k_schedule, std::to_string(g.samples), std::to_string(g.n),
                     number(g.final_mean), number(g.final_std), number(g.last_mean), number(g.last_std)});
    for (double v : g.metric_means) cells.back().push_back(number(v));
  }
  return cells;
}

CollectReport Collect(const SweepFile& sweep, const std::vector<Run>& runs, const CollectSettings& settings) {
  settings.Validate();
  CollectReport report;
  struct Loaded {
    const Run* run;
    common::CsvTable table;
    std::vector<plots::ProgressRow> rows;
  };
  std::vector<Loaded> loaded;
  std::vector<std::string> columns;
  for (const Run& run : runs) {
    const std::string path = (fs::path(run.dir) / kProgressFile).string();
    if (!fs::exists(path)) {
      report.missing.push_back(run.name);
      continue;
    }
    Loaded l{&run, common::ReadCsv(path), plots::ReadProgressLog(path)};
    if (l.rows.empty()) {
      report.missing.push_back(run.name);
      continue;
    }
    for (const std::string& c : l.table.header) {
      if (std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
    }
    loaded.push_back(std::move(l));
  }
  if (loaded.empty()) {
    throw std::runtime_error("sweep " + sweep.name + ": no run under " + sweep.out +
                             " has a progress.csv with rows yet (m3po sweep plan shows each run's state)");
  }
  const std::vector<std::string> grid_columns = {"run", "algo", "env", "k_schedule", "seed"};
  std::vector<std::string> added;
  for (const std::string& c : grid_columns) {
    if (std::find(columns.begin(), columns.end(), c) == columns.end()) added.push_back(c);
  }

  // The table.
  std::ostringstream csv;
  for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i];
  for (const std::string& c : added) csv << "," << c;
  csv << "\n";
  for (const Loaded& l : loaded) {
    std::vector<int> index;  // Column of the file per table column, -1 when absent.
    for (const std::string& c : columns) {
      const auto it = std::find(l.table.header.begin(), l.table.header.end(), c);
      index.push_back(it == l.table.header.end() ? -1 : static_cast<int>(it - l.table.header.begin()));
    }
    const std::map<std::string, std::string> grid = {{"run", l.run->name},
                                                     {"algo", l.run->algo},
                                                     {"env", l.run->env},
                                                     {"k_schedule", KColumn(*l.run)},
                                                     {"seed", std::to_string(l.run->seed)}};
    for (const auto& row : l.table.rows) {
      for (size_t i = 0; i < columns.size(); ++i) {
        csv << (i ? "," : "") << (index[i] < 0 ? "nan" : row[index[i]]);
      }
      for (const std::string& c : added) csv << "," << grid.at(c);
      csv << "\n";
      ++report.rows;
    }
    ++report.runs_with_rows;
  }
  fs::create_directories(settings.out_dir);
  report.table = (fs::path(settings.out_dir) / kProgressFile).string();
  common::WriteFileAtomically(report.table, csv.str());

  // The summary, before the figures: it needs no gnuplot, so a drawing error cannot cost it.
  std::vector<RunRows> collected;
  for (const Loaded& l : loaded) collected.push_back({*l.run, l.rows});
  report.summary = SummariseFinalResults(collected, sweep.metrics, sweep.last);
  report.notes = report.summary.notes;
  report.written.push_back(WriteSummary(report.summary, settings.out_dir));
  if (!settings.draw) return report;

  // The figures: one per (metric, env), one curve per label, mean +- std across seeds.
  for (const std::string& metric_name : sweep.metrics) {
    const plots::Metric metric = plots::ParseMetric(metric_name);
    for (const std::string& env : sweep.envs) {
      std::vector<std::pair<std::string, std::vector<plots::ProgressRow>>> curves_in;
      for (const Loaded& l : loaded) {
        if (l.run->env != env) continue;
        std::vector<plots::ProgressRow> rows = l.rows;
        for (plots::ProgressRow& r : rows) r.algo = CurveLabel(sweep, *l.run);
        curves_in.emplace_back(l.table.path, std::move(rows));
      }
      if (curves_in.empty()) {
        report.notes.push_back(metric_name + "-" + env + ": no run of " + env + " has rows yet");
        continue;
      }
      plots::CurvesData data;
      try {
        data = plots::ComputeCurves(curves_in, metric);
      } catch (const std::runtime_error& e) {
        report.notes.push_back(metric_name + "-" + env + ": not drawn: " + e.what());
        continue;
      }
      for (const std::string& g : data.empty_groups) {
        report.notes.push_back(metric_name + "-" + env + ": " + g + " has no measured " + plots::ColumnOf(metric));
      }
      const std::string image = (fs::path(settings.out_dir) / (metric_name + "-" + FolderSafe(env) + ".png")).string();
      const plots::Rendered r = plots::Render(plots::CurvesFigure(data), image, settings.render);
      report.written.push_back(r.image);
      report.written.push_back(r.data);
      report.written.push_back(r.script);
      if (!r.messages.empty()) report.notes.push_back(image + ": gnuplot said: " + r.messages);
    }
  }
  return report;
}

}  // namespace m3po::sweep
