// The estimator study's logs (estimates-study.csv, docs/logs.md) read back:
// one estimate at every resolution of one units / aggregation setting, its
// curves against samples (mean across runs) and, per resolution, the numbers
// that decide whether it carries signal: its value, its standard error, how
// far it moves from epoch to epoch and how often it stays off its caps.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "plots/curves.h"
#include "plots/render.h"

namespace m3po::plots {

enum class StudyMetric { kEpsM, kEpsMPrime, kEpsPi };

// "eps_m", "eps_m_prime", "eps_pi"; throws std::invalid_argument listing them.
StudyMetric ParseStudyMetric(const std::string& text);
std::string ToString(StudyMetric metric);

// Which rows: units target | std | pre-tanh or action-cell (eps_pi's), aggregation
// joint | per-dim (eps_pi: joint).
struct StudySelection {
  StudyMetric metric = StudyMetric::kEpsM;
  std::string units = "std";
  std::string aggregation = "joint";

  // Throws std::invalid_argument naming the option for a units or
  // aggregation the metric has no rows of.
  void Validate() const;
};

// One row of the selection: an epoch's value at one resolution.
struct StudyPoint {
  long samples = 0;
  double resolution = 0;
  double value = 0;      // nan: not measured that epoch.
  double std_error = 0;
};

// The selection's rows of one estimates-study.csv (columns by name; a file
// without eps_pi's columns has no eps_pi to select). Throws std::runtime_error
// naming the file for a missing column and "file:line: ..." for a value
// outside [0, 1] (or nan) or a resolution that is not positive.
std::vector<StudyPoint> ReadStudyLog(const std::string& path, const StudySelection& selection);

// Per resolution, over every run and epoch with a measured value.
struct StudySummary {
  double resolution = 0;
  int runs = 0;
  int epochs = 0;               // Measured (run, epoch) values.
  double mean = 0;              // Of the values.
  double median_std_error = 0;
  double mean_move = 0;         // Mean |value - previous epoch's value| within a run; nan with < 2 epochs.
  double share_inside = 0;      // Share of values in (0.05, 0.95): off both caps.
};

struct StudyData {
  StudySelection selection;
  std::vector<double> resolutions;      // Increasing.
  std::vector<std::vector<CurvePoint>> curves;  // Per resolution: mean and std across runs against samples.
  std::vector<StudySummary> summaries;  // Per resolution.
};

// runs: (file, its points). Throws std::runtime_error when no run has a
// measured value of the selection.
StudyData ComputeStudy(const std::vector<std::pair<std::string, std::vector<StudyPoint>>>& runs,
                       const StudySelection& selection);

// CSV columns resolution, samples, n, mean, std (one block per resolution),
// a line per resolution against samples with the caps 0.05 and 0.95 marked.
Figure StudyFigure(const StudyData& data);

}  // namespace m3po::plots
