// Learning and estimator curves from training logs: for each (algo, env), the
// mean and standard deviation across seeds of one metric against samples.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "plots/progress_log.h"
#include "plots/render.h"

namespace m3po::plots {

enum class Metric { kReturn, kEpsM, kEpsPi, kEpsMPrime, kSlope, kK };

// "return" (the return_mean column), "eps_m", "eps_pi", "eps_m_prime",
// "slope", "k"; throws std::invalid_argument listing them otherwise.
Metric ParseMetric(const std::string& text);
std::string ToString(Metric metric);
// The progress.csv column a metric reads.
std::string ColumnOf(Metric metric);
double ValueOf(const ProgressRow& row, Metric metric);

struct CurvePoint {
  long samples = 0;
  int n = 0;          // Seeds with a measured (not nan) value at these samples.
  double mean = 0.0;
  double std = 0.0;   // Sample standard deviation (n - 1 in the denominator); 0 when n = 1.
};

// The point of measured values at one samples count (values non-empty).
CurvePoint PointOf(long samples, const std::vector<double>& values);

struct CurveGroup {
  std::string algo, env;
  std::vector<long> seeds;          // Every seed seen in the group, sorted.
  std::vector<CurvePoint> points;   // Increasing samples; only points with n >= 1.
};

struct CurvesData {
  Metric metric = Metric::kReturn;
  std::vector<CurveGroup> groups;  // Sorted by (algo, env); groups without any measured value are left out.
  std::vector<std::string> empty_groups;  // "algo/env" of the groups left out.
};

// One run is (its file, its rows). Throws std::runtime_error when the same
// (algo, env, seed, samples) appears twice (naming the files), or when no
// group has a measured value of the metric.
CurvesData ComputeCurves(const std::vector<std::pair<std::string, std::vector<ProgressRow>>>& runs,
                         Metric metric);

// CSV columns algo, env, samples, n, mean, std; one block per group (two
// blank lines between). Each group is a line with a mean +- std band.
Figure CurvesFigure(const CurvesData& data);

}  // namespace m3po::plots
