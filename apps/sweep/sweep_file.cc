#include "apps/sweep/sweep_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "agent/algorithm.h"
#include "common/file_io.h"
#include "common/ini.h"
#include "plots/curves.h"

namespace m3po::sweep {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

bool IsName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '.' || c == '_' || c == '-';
  });
}

// Keys are compared with '_' read as '-' (k_schedules == k-schedules).
std::string NormalKey(std::string key) {
  std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) {
    return c == '_' ? '-' : static_cast<char>(std::tolower(c));
  });
  return key;
}

std::string Resolve(const std::string& dir, const std::string& value) {
  const fs::path p(value);
  return (p.is_absolute() ? p : fs::path(dir) / p).lexically_normal().string();
}

long ParseLong(const std::string& text, const std::string& where) {
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) throw std::invalid_argument(where + "'" + text + "' is not an integer");
  return v;
}

// One integer setting in [lo, hi].
int ParseInt(const std::string& value, const std::string& where, long lo, long hi) {
  const std::vector<std::string> w = Words(value);
  if (w.size() != 1) throw std::invalid_argument(where + "expected one integer, got '" + value + "'");
  const long v = ParseLong(w[0], where);
  if (v < lo || v > hi) {
    throw std::invalid_argument(where + "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "], got " + w[0]);
  }
  return static_cast<int>(v);
}

// A list of distinct names (or k specs, which may hold ':' ',' '=').
std::vector<std::string> ParseList(const std::string& value, const std::string& where, bool spec) {
  std::vector<std::string> items = Words(value);
  if (items.empty()) throw std::invalid_argument(where + "needs at least one value");
  std::set<std::string> seen;
  for (const std::string& item : items) {
    const bool ok = spec ? item.find_first_of("'\"\\$`") == std::string::npos : IsName(item);
    if (!ok) {
      throw std::invalid_argument(where + "'" + item + "' is not a valid " +
                                  (spec ? "k schedule (no quotes, '\\', '$' or '`')" : "name ([A-Za-z0-9._-]+)"));
    }
    if (!seen.insert(item).second) throw std::invalid_argument(where + "'" + item + "' is listed twice");
  }
  return items;
}

// Seeds: integers >= 0 and inclusive ranges A..B, at most kMaxRuns in all.
// Counted, never stepped past B (B may be the largest long), and checked for
// repeats in a set (a 100,000-seed range was quadratic in a list).
std::vector<long> ParseSeeds(const std::string& value, const std::string& where) {
  std::vector<long> seeds;
  std::set<long> seen;
  for (const std::string& item : Words(value)) {
    const size_t dots = item.find("..");
    long lo = 0, hi = 0;
    if (dots == std::string::npos) {
      lo = hi = ParseLong(item, where);
    } else {
      lo = ParseLong(item.substr(0, dots), where);
      hi = ParseLong(item.substr(dots + 2), where);
    }
    if (lo < 0) throw std::invalid_argument(where + "seeds must be >= 0, got " + std::to_string(lo));
    if (hi < lo) throw std::invalid_argument(where + "range '" + item + "' is empty");
    // hi - lo cannot overflow: both are >= 0.
    if (hi - lo >= kMaxRuns - static_cast<long>(seeds.size())) {
      throw std::invalid_argument(where + "more than " + std::to_string(kMaxRuns) + " seeds (at '" + item + "')");
    }
    for (long n = 0; n <= hi - lo; ++n) {
      if (!seen.insert(lo + n).second) {
        throw std::invalid_argument(where + "seed " + std::to_string(lo + n) + " is listed twice");
      }
      seeds.push_back(lo + n);
    }
  }
  if (seeds.empty()) throw std::invalid_argument(where + "needs at least one seed");
  return seeds;
}

// The flags the grid itself sets; [train] may not set them.
const std::set<std::string>& GridFlags() {
  static const std::set<std::string> k = {"env", "algo", "k-schedule", "seed", "epochs", "out", "resume"};
  return k;
}

}  // namespace

void SweepFile::Validate() const {
  const std::string where = path + ": ";
  if (!IsName(name)) throw std::invalid_argument(where + "name must match [A-Za-z0-9._-]+, got '" + name + "'");
  if (out.empty()) throw std::invalid_argument(where + "out (the output root) is required");
  if (envs.empty()) throw std::invalid_argument(where + "[grid] envs is required");
  if (algos.empty()) throw std::invalid_argument(where + "[grid] algos is required");
  if (k_schedules.empty()) throw std::invalid_argument(where + "[grid] k_schedules is required");
  if (seeds.empty()) throw std::invalid_argument(where + "[grid] seeds is required");
  const std::string max_epochs = std::to_string(kMaxEpochs);
  if (epochs < 1 || epochs > kMaxEpochs) {
    throw std::invalid_argument(where + "[grid] epochs must be in [1, " + max_epochs + "], got " + std::to_string(epochs));
  }
  for (const std::string& a : algos) {
    agent::FindAlgorithm(a, where + "[grid] algos: ");
  }
  // Each factor is at most kMaxRuns here, so the running product cannot overflow.
  long runs = 1;
  for (const size_t n : {envs.size(), algos.size(), k_schedules.size(), seeds.size()}) {
    runs *= static_cast<long>(n);
    if (static_cast<long>(n) > kMaxRuns || runs > kMaxRuns) {
      throw std::invalid_argument(where + "[grid] has more than " + std::to_string(kMaxRuns) +
                                  " runs (envs x algos x k_schedules x seeds)");
    }
  }
  if (slurm.cpus_per_task < 1 || slurm.cpus_per_task > 1024) {
    throw std::invalid_argument(where + "[slurm] cpus_per_task must be in [1, 1024]");
  }
  if (slurm.max_parallel < 0 || slurm.max_parallel > 100000) {
    throw std::invalid_argument(where + "[slurm] max_parallel must be in [0, 100000]");
  }
  if (metrics.empty()) throw std::invalid_argument(where + "[collect] metrics needs at least one metric");
  if (last < 1 || last > kMaxEpochs) throw std::invalid_argument(where + "[collect] last must be in [1, " + max_epochs + "]");
}

SweepFile ParseSweepFile(const std::string& text, const std::string& path) {
  SweepFile f;
  f.path = path;
  f.dir = fs::path(path).parent_path().string();
  if (f.dir.empty()) f.dir = ".";
  std::set<std::string> seen;  // "section/key"
  bool have_epochs = false;
  common::IniSyntax syntax;
  syntax.sections = {"grid", "train", "slurm", "collect"};
  syntax.lower_case_keys = true;
  for (const common::IniEntry& e : common::ParseIni(text, path, syntax)) {
    const std::string& where = e.where;
    const std::string& section = e.section;
    const std::string& key = e.key;
    const std::string& value = e.value;
    seen.insert(section + "/" + key);
    const std::string at = where + (section.empty() ? "" : "[" + section + "] ") + key + ": ";
    if (section.empty()) {
      if (key == "name") {
        f.name = value;
        if (!IsName(value)) throw std::invalid_argument(at + "must match [A-Za-z0-9._-]+, got '" + value + "'");
      } else if (key == "out") {
        if (value.empty()) throw std::invalid_argument(at + "needs a folder");
        f.out = Resolve(f.dir, value);
      } else if (key == "trainer") {
        if (!value.empty()) f.trainer = value.find('/') == std::string::npos ? value : Resolve(f.dir, value);
      } else {
        throw std::invalid_argument(where + "unknown key '" + key +
                                    "' before any section (name, out, trainer; or start a [grid] section)");
      }
    } else if (section == "grid") {
      if (key == "envs") {
        f.envs = ParseList(value, at, false);
      } else if (key == "algos") {
        f.algos = ParseList(value, at, false);
        for (const std::string& a : f.algos) {
          agent::FindAlgorithm(a, at);
        }
      } else if (key == "k-schedules") {
        f.k_schedules = ParseList(value, at, true);
        for (const std::string& k : f.k_schedules) {
          const std::string kind = k.substr(0, k.find(':'));
          if (kind != "fixed" && kind != "linear" && kind != "m3po-h" && kind != "bound") {
            throw std::invalid_argument(at + "'" + k + "' is not fixed:K, linear:x,y,a,b, m3po-h:a,b or bound[...]");
          }
        }
      } else if (key == "seeds") {
        f.seeds = ParseSeeds(value, at);
      } else if (key == "epochs") {
        f.epochs = ParseInt(value, at, 1, kMaxEpochs);
        have_epochs = true;
      } else {
        throw std::invalid_argument(where + "unknown key '" + key + "' in [grid] (envs, algos, k_schedules, seeds, epochs)");
      }
    } else if (section == "train") {
      if (GridFlags().count(key)) {
        throw std::invalid_argument(at + "is set by the grid or the runner, not by [train]");
      }
      if (!IsName(key) || key.front() == '-') throw std::invalid_argument(where + "'" + key + "' is not a flag name");
      if (value.empty() || value.find_first_of("\n") != std::string::npos) {
        throw std::invalid_argument(at + "needs a value");
      }
      std::string v = value;
      if (key == "config") {
        v = Resolve(f.dir, value);
        if (!fs::is_regular_file(v)) throw std::invalid_argument(at + "no such file '" + v + "'");
      }
      f.train_flags.emplace_back(key, v);
      f.train_where.push_back(at);
    } else if (section == "slurm") {
      if (key == "cpus-per-task") {
        f.slurm.cpus_per_task = ParseInt(value, at, 1, 1024);
      } else if (key == "max-parallel") {
        f.slurm.max_parallel = ParseInt(value, at, 0, 100000);
      } else if (key == "mem" || key == "time" || key == "partition" || key == "account") {
        const std::vector<std::string> w = Words(value);
        if (w.size() > 1 || (!w.empty() && w[0].find_first_of("'\"\\$`") != std::string::npos)) {
          throw std::invalid_argument(at + "expected one word, got '" + value + "'");
        }
        const std::string v = w.empty() ? "" : w[0];
        if (key == "mem") f.slurm.mem = v;
        if (key == "time") f.slurm.time = v;
        if (key == "partition") f.slurm.partition = v;
        if (key == "account") f.slurm.account = v;
      } else {
        throw std::invalid_argument(where + "unknown key '" + key +
                                    "' in [slurm] (cpus_per_task, mem, time, partition, account, max_parallel)");
      }
    } else if (section == "collect") {
      if (key == "metrics") {
        f.metrics = ParseList(value, at, false);
        for (const std::string& m : f.metrics) {
          try {
            plots::ParseMetric(m);
          } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(at + e.what());
          }
        }
      } else if (key == "last") {
        f.last = ParseInt(value, at, 1, kMaxEpochs);
      } else {
        throw std::invalid_argument(where + "unknown key '" + key + "' in [collect] (metrics, last)");
      }
    }
  }
  const std::string where = path + ": ";
  if (f.name.empty()) throw std::invalid_argument(where + "missing `name = ...` (before any section)");
  if (f.out.empty()) throw std::invalid_argument(where + "missing `out = FOLDER` (before any section)");
  for (const char* k : {"envs", "algos", "k_schedules", "seeds"}) {
    const std::string nk = NormalKey(k);
    if (!seen.count("grid/" + nk)) throw std::invalid_argument(where + "missing [grid] " + k);
  }
  if (!have_epochs) throw std::invalid_argument(where + "missing [grid] epochs (the budget of every run)");
  f.Validate();
  return f;
}

SweepFile LoadSweepFile(const std::string& path) { return ParseSweepFile(common::ReadFile(path), path); }

}  // namespace m3po::sweep
