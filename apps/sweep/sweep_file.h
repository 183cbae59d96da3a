// A sweep file: the grid of `m3po train` runs behind one figure, with the
// budget, the flags every run shares and the Slurm resources (docs/sweeps.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace m3po::sweep {

// Resources of one Slurm array task (one run). Empty strings are left out of
// the script, so the cluster's defaults apply.
struct SlurmResources {
  int cpus_per_task = 1;     // --cpus-per-task, in [1, 1024]; the trainer uses one thread.
  std::string mem = "4G";    // --mem, Slurm's syntax (e.g. 4G, 1500M).
  std::string time = "04:00:00";  // --time, Slurm's syntax ([D-]HH:MM:SS or minutes).
  std::string partition;     // --partition, optional.
  std::string account;       // --account, optional.
  int max_parallel = 0;      // Array throttle "%N" (0: no limit), in [0, 100000].
};

// The most runs one sweep file may describe: a Slurm array holds at most a few
// hundred thousand tasks, and 100,000 runs of even the tiniest budget are
// days of CPU; the plan, the status scan and the runner stay linear below it.
inline constexpr long kMaxRuns = 100000;

// The most epochs a run may have, and so the most evaluations [collect] last
// may average.
inline constexpr int kMaxEpochs = 1000000;

struct SweepFile {
  std::string path;          // As given to LoadSweepFile, for messages.
  std::string dir;           // Folder of the file: relative paths in it resolve against it.

  std::string name;          // [A-Za-z0-9._-]+; names the Slurm job and the script.
  std::string out;           // Output root (resolved): one folder per run below it.
  std::string trainer;       // Trainer executable (resolved); empty: the running m3po.

  // [grid]: the runs are the product envs x algos x k_schedules x seeds.
  std::vector<std::string> envs;
  std::vector<std::string> algos;        // agent/algorithm.h: m3po | m2po | pearl-rnn | pearl-vanilla | sac | mbpo | l2a.
  std::vector<std::string> k_schedules;  // `m3po train --k-schedule` specs.
  std::vector<long> seeds;               // Distinct, >= 0; the grid has at most kMaxRuns runs.
  int epochs = 0;                        // Budget N of every run, in [1, kMaxEpochs].

  // [train]: `--key value` added to every fresh `m3po train`, in file order.
  // A `config` value is a path resolved against dir.
  std::vector<std::pair<std::string, std::string>> train_flags;
  std::vector<std::string> train_where;  // "path:line: [train] key: " of each, for messages.

  SlurmResources slurm;                  // [slurm]

  // [collect]: the progress.csv metrics `m3po sweep collect` draws
  // (plots::ParseMetric names). Default: return.
  std::vector<std::string> metrics = {"return"};
  // [collect] last: the summary's lastN columns average each run's last N
  // evaluations, in [1, kMaxEpochs]. Default 2.
  int last = 2;

  // Throws std::invalid_argument naming the file and the field.
  void Validate() const;
};

// Parses the INI text of a sweep file (docs/sweeps.md): `key = value` lines,
// `[section]` headers, '#' comments, lists separated by spaces. path is used
// for messages and to resolve relative paths. Throws std::invalid_argument
// with "path:line: ..." for an unknown section or key, a repeated key, a bad
// value, and "path: ..." for a missing required key.
SweepFile ParseSweepFile(const std::string& text, const std::string& path);

// Reads and parses path; throws std::runtime_error naming it when unreadable.
SweepFile LoadSweepFile(const std::string& path);

}  // namespace m3po::sweep
