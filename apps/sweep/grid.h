// The runs of a sweep: the grid's product in a fixed order, each with a
// unique folder name, and the `m3po train` arguments that run it.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "apps/sweep/sweep_file.h"

namespace m3po::sweep {

// config.ini's key-values as the trainer now spells them (0.1 for an older
// build's 0.10000000000000001, auto for its -1e9), without the keys it does not know.
using SettingsSpelling =
    std::function<std::map<std::string, std::string>(const std::map<std::string, std::string>&)>;

struct Run {
  int index = 0;           // Position in the grid, from 0 (the Slurm array index).
  std::string name;        // Folder name: ENV__ALGO__K__seedS (K with ':' ',' '=' as '-'; "none" for pearl).
  std::string env, algo;
  std::string k_schedule;  // Empty for pearl, which has no model rollouts and so no k.
  long seed = 0;
  std::string dir;         // out/name.
  // Every `m3po train` setting of the run as config.ini spells it (the [train]
  // config and values with the grid's over them). Filled by the CLI, which
  // knows the trainer's settings; empty when the trainer is another build,
  // and then InspectRun checks env, algo, k-schedule, seed and epochs only.
  std::map<std::string, std::string> settings;
  SettingsSpelling spelling;  // Applied to config.ini before comparing it with settings; empty: as written.
};

// The product envs x algos x k_schedules x seeds, seeds varying fastest,
// except that pearl gets one run per (env, seed) with no k schedule: it has
// no model rollouts, and `m3po train` refuses a k schedule for it.
// Throws std::invalid_argument naming the file when two runs would share a
// folder (k schedules that differ only in punctuation).
std::vector<Run> ExpandGrid(const SweepFile& sweep);

// "fixed:1" -> "fixed-1"; keeps [A-Za-z0-9._-], writes anything else as '-'.
std::string FolderSafe(const std::string& text);

// The run whose name is name; throws std::invalid_argument naming the sweep
// file when there is none.
const Run& FindRun(const std::vector<Run>& runs, const std::string& name, const std::string& sweep_path);

// Arguments after the trainer executable: a fresh run is
//   train --env E --algo A --k-schedule K --seed S --epochs N [--key value]... --out DIR
// (the [train] flags in file order; no --k-schedule for pearl); a resumed one is `train --resume DIR`,
// which restores every setting from the run's checkpoint. With `threads`, both
// end in `--threads N` (in place of any [train] threads): results do not depend on it.
std::vector<std::string> TrainArgs(const SweepFile& sweep, const Run& run, bool resume,
                                   std::optional<int> threads = std::nullopt);

// args joined with spaces, each quoted for /bin/sh when it needs it.
std::string ShellJoin(const std::vector<std::string>& args);
std::string ShellQuote(const std::string& arg);

}  // namespace m3po::sweep
