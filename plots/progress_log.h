// One training run's progress.csv (schema: docs/logs.md).
#pragma once

#include <string>
#include <vector>

namespace m3po::plots {

// One evaluation row. Unmeasured quantities are NaN (written "nan").
struct ProgressRow {
  long samples = 0;
  long epoch = 0;
  double return_mean = 0.0;
  double return_std = 0.0;
  double eps_m = 0.0;
  double eps_pi = 0.0;
  double eps_m_prime = 0.0;
  double slope = 0.0;
  double k = 0.0;  // Integer when measured; NaN allowed.
  long seed = 0;
  std::string algo;
  std::string env;
};

// The required columns of docs/logs.md, in order.
const std::vector<std::string>& ProgressColumns();

// Reads a progress.csv; columns are matched by header name and extra columns
// are ignored. Throws std::runtime_error naming the file for a missing
// required column or an empty file, "file:line: ..." for a malformed row
// (field count, a number that does not parse, an empty algo or env) and
// "file:line:column: ..." for a value no run logs: samples, epoch or seed not
// an integer in [0, 2^53], k not nan or an integer in [1, 10000], an eps_*
// outside [0, 1], a negative return_std or an infinite return.
std::vector<ProgressRow> ReadProgressLog(const std::string& path);
// The same on text read from path (which messages name).
std::vector<ProgressRow> ParseProgressLog(const std::string& text, const std::string& path);

// A run folder holds its logs (file, e.g. "progress.csv"); a path ending in
// ".csv" is read as is.
std::string RunFilePath(const std::string& run, const std::string& file);
inline std::string ProgressPath(const std::string& run) { return RunFilePath(run, "progress.csv"); }

}  // namespace m3po::plots
