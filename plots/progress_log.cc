#include "plots/progress_log.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bounds/theorems.h"
#include "common/csv.h"
#include "common/file_io.h"
#include "common/number_format.h"

namespace m3po::plots {

const std::vector<std::string>& ProgressColumns() {
  static const std::vector<std::string> kColumns = {
      "samples", "epoch", "return_mean", "return_std", "eps_m", "eps_pi",
      "eps_m_prime", "slope", "k", "seed", "algo", "env"};
  return kColumns;
}

std::vector<ProgressRow> ReadProgressLog(const std::string& path) {
  return ParseProgressLog(common::ReadFile(path), path);
}

std::vector<ProgressRow> ParseProgressLog(const std::string& text, const std::string& path) {
  const common::CsvTable t = common::ParseCsv(text, path);
  std::vector<int> col;
  for (const std::string& name : ProgressColumns()) col.push_back(t.Column(name));
  enum { kSamples, kEpoch, kReturnMean, kReturnStd, kEpsM, kEpsPi, kEpsMPrime, kSlope, kK, kSeed, kAlgo, kEnv };

  std::vector<ProgressRow> rows;
  rows.reserve(t.rows.size());
  for (int r = 0; r < static_cast<int>(t.rows.size()); ++r) {
    // "file:line:column: " (the column's 1-based field number), then its name.
    const auto fail = [&](int which, const std::string& why) {
      return std::runtime_error(path + ":" + std::to_string(t.line_numbers[r]) + ":" + std::to_string(col[which] + 1) +
                                ": column '" + ProgressColumns()[which] + "': '" + t.rows[r][col[which]] + "' " + why);
    };
    // A value in [lo, hi], or nan where the column allows it: out-of-range values
    // are refused, never drawn (1e308 samples became -2^63 on the axis).
    const auto in_range = [&](int which, double lo, double hi, bool nan_ok) {
      const double x = t.Number(r, col[which]);
      if (std::isnan(x) && nan_ok) return x;
      if (!(x >= lo && x <= hi)) {
        throw fail(which, "is outside [" + common::FormatNumber(lo) + ", " + common::FormatNumber(hi) + "]" +
                              (nan_ok ? " (or nan)" : ""));
      }
      return x;
    };
    // Integer columns: samples, epoch and seed must be measured; k may be nan.
    const auto integer = [&](int which, double lo, double hi, bool nan_ok) {
      const double x = in_range(which, lo, hi, nan_ok);
      if (!std::isnan(x) && x != std::floor(x)) throw fail(which, "is not an integer");
      return x;
    };
    constexpr double kExact = 9007199254740992.0;  // 2^53: counts beyond are not exact in a double.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    ProgressRow row;
    row.samples = static_cast<long>(integer(kSamples, 0, kExact, false));
    row.epoch = static_cast<long>(integer(kEpoch, 0, kExact, false));
    row.return_mean = in_range(kReturnMean, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), true);
    row.return_std = in_range(kReturnStd, 0, std::numeric_limits<double>::max(), true);
    // TV distances (Definitions 1 and 2, Theorem 3).
    row.eps_m = in_range(kEpsM, 0, 1, true);
    row.eps_pi = in_range(kEpsPi, 0, 1, true);
    row.eps_m_prime = in_range(kEpsMPrime, 0, 1, true);
    row.slope = in_range(kSlope, -kInf, kInf, true);
    row.k = integer(kK, 1, bounds::kMaxBranchLength, true);
    row.seed = static_cast<long>(integer(kSeed, 0, kExact, false));
    row.algo = t.rows[r][col[kAlgo]];
    row.env = t.rows[r][col[kEnv]];
    const std::string where = path + ":" + std::to_string(t.line_numbers[r]) + ": ";
    if (row.algo.empty()) throw std::runtime_error(where + "column 'algo' is empty");
    if (row.env.empty()) throw std::runtime_error(where + "column 'env' is empty");
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string RunFilePath(const std::string& run, const std::string& file) {
  const std::string suffix = ".csv";
  if (run.size() >= suffix.size() && run.compare(run.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return run;
  }
  return run + "/" + file;
}

}  // namespace m3po::plots
