// `m3po sweep collect`: every run's progress.csv in one table, the final
// results per group across seeds, and the comparison curves (mean +- std
// across seeds) drawn by plots/.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "apps/sweep/grid.h"
#include "apps/sweep/sweep_file.h"
#include "plots/progress_log.h"
#include "plots/render.h"

namespace m3po::sweep {

struct CollectSettings {
  std::string out_dir;          // Created if missing.
  plots::RenderSettings render; // Image size and gnuplot.
  bool draw = true;             // false: the table only (no gnuplot needed).

  // Throws std::invalid_argument naming the parameter.
  void Validate() const;
};

// The final results of one (env, algo, k_schedule) group: the runs of a
// curve (CurveLabel) that have rows.
struct SummaryRow {
  std::string env, algo;
  std::string k_schedule;    // "none" for pearl; ',' written as '/'.
  long samples = 0;          // The largest samples value at which every run of the group has a row.
  int n = 0;                 // Runs.
  // return_mean of each run's last row at `samples`, across runs: mean and
  // sample standard deviation (nan for one run).
  double final_mean = 0.0, final_std = 0.0;
  // The same of each run's average over its last Summary::last evaluations up
  // to that row (fewer when it has fewer): less noisy than one evaluation.
  double last_mean = 0.0, last_std = 0.0;
  std::vector<double> metric_means;  // Per Summary::metrics, at that row: mean over the runs that measured it, else nan.
};

struct Summary {
  std::vector<std::string> metrics;  // The sweep's metrics other than return.
  int last = 2;                      // Evaluations averaged by SummaryRow::last_mean.
  std::vector<SummaryRow> groups;    // In grid order of their first runs.
  std::vector<std::string> notes;    // Groups left out, and why.
};

// One run's progress rows as Collect read them.
struct RunRows {
  Run run;
  std::vector<plots::ProgressRow> rows;  // File order.
};

// The final results of each group, compared at equal samples: a group with a
// crashed or unfinished run is summarised at the budget all its runs
// reached. A group whose runs share no samples value is noted, not
// summarised. metrics are plots::ParseMetric names; "return" is skipped (it
// has its own columns). last >= 1: the evaluations SummaryRow::last_mean averages.
Summary SummariseFinalResults(const std::vector<RunRows>& runs, const std::vector<std::string>& metrics,
                              int last);

// The header and one row per group of the summary, each number written by
// `number` (common::FormatNumber for summary.csv, fewer digits on a screen).
// Columns: env, algo, k_schedule, samples, n, final_mean, final_std,
// lastN_mean, lastN_std (N = Summary::last), then METRIC_mean per Summary::metrics.
std::vector<std::vector<std::string>> SummaryCells(const Summary& summary,
                                                   const std::function<std::string(double)>& number);

struct CollectReport {
  std::string table;                 // out_dir/progress.csv.
  Summary summary;                   // Also written to out_dir/summary.csv.
  int runs_with_rows = 0;
  std::vector<std::string> missing;  // Runs without a progress.csv (or with no rows).
  long rows = 0;
  std::vector<std::string> written;  // summary.csv, then every image, data and script file.
  std::vector<std::string> notes;    // Summary groups and figures left out, and why.
};

// The legend label of a run: its algo, followed by its k schedule when the
// sweep has more than one and the run has one (not pearl); ',' is written as
// '/' (the plots' CSV has no quoting).
std::string CurveLabel(const SweepFile& sweep, const Run& run);

// Reads each run's progress.csv. The table has the union of their columns
// (first seen first; a column a file lacks is "nan" there) followed by any of
// run, algo, env, k_schedule, seed that were absent, filled from the grid
// (k_schedule "none" for pearl).
// Then writes out_dir/summary.csv (SummariseFinalResults, SummaryCells).
// Then, for each metric of the sweep file and each env, draws
// out_dir/METRIC-ENV.png with one curve per label (plots::CurvesFigure). A
// metric without any measured value for an env is noted, not drawn. Throws
// std::runtime_error when no run has a progress row, and passes on the
// plots' errors (a malformed progress.csv names its file and line).
CollectReport Collect(const SweepFile& sweep, const std::vector<Run>& runs, const CollectSettings& settings);

}  // namespace m3po::sweep
