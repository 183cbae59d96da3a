// What a run folder says about its run: not started, interrupted (resume it),
// finished (skip it), or at odds with the sweep file (refuse to touch it).
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "apps/sweep/grid.h"

namespace m3po::sweep {

// Files of a run folder. The first three are the trainer's (agent/trainer.h);
// the others are the sweep runner's own.
inline constexpr const char* kConfigFile = "config.ini";       // Resolved settings, written at start.
inline constexpr const char* kCheckpointFile = "checkpoint.bin";  // Written after every epoch.
inline constexpr const char* kProgressFile = "progress.csv";   // docs/logs.md.
inline constexpr const char* kLockFile = "run.lock";           // Locked by the trainer running in the folder.
inline constexpr const char* kLogFile = "train.log";           // The trainer's stdout and stderr, appended.
inline constexpr const char* kDoneFile = "sweep-done";         // The trainer exited 0.
inline constexpr const char* kFailedFile = "sweep-failed";     // The last attempt exited non-zero.

enum class RunState {
  kNotStarted,   // No checkpoint: start it fresh (a folder without checkpoint is reused).
  kInterrupted,  // A checkpoint but not finished: `m3po train --resume DIR`.
  kFinished,     // Skip it.
  kConflict,     // config.ini disagrees with the sweep (another budget or grid point): never touched.
  kRunning,      // A trainer holds the folder's run.lock now (another sweep or shell): left to it.
};

std::string ToString(RunState state);

struct RunStatus {
  RunState state = RunState::kNotStarted;
  long rows = 0;          // Rows in progress.csv (0 when missing or unreadable).
  long last_epoch = -1;   // epoch column of the last row, -1 when none.
  long last_samples = -1; // samples column of the last row, -1 when none.
  std::string failure;    // Content of sweep-failed (the last attempt's exit), or "".
  std::string detail;     // One line for `m3po sweep plan`.
};

// The `key = value` lines ('#' comments) of INI text such as the trainer's
// config.ini ('_' in keys read as '-'); throws naming `name` and the line when
// it cannot be parsed. ReadKeyValues reads the file at path.
std::map<std::string, std::string> KeyValues(const std::string& text, const std::string& name);
std::map<std::string, std::string> ReadKeyValues(const std::string& path);

// A run is finished when its folder holds sweep-done (its trainer exited 0:
// `m3po train` returns 0 only after its last epoch), or, for runs not made by
// a sweep, when progress.csv's last row has samples >= epochs x
// steps-per-epoch of config.ini. It conflicts when config.ini's env, algo,
// k-schedule, seed or epochs differ from the run's. Interrupted: a
// checkpoint.bin and neither of those. Running: a trainer holds run.lock
// (checked first: a running folder is left alone whatever it holds).
// With run.settings filled it also conflicts when config.ini has any of those
// settings at another value (agent::IsResultNeutral ones aside): a folder left by
// another sweep, an edited sweep file or a build with other defaults is not
// this run, so it is neither skipped nor resumed. Keys only one side has (a
// setting added or removed between builds) are not compared.
RunStatus InspectRun(const Run& run, int epochs);

// A sweep's runs sorted by InspectRun, for the backends that start them.
struct Triage {
  struct ToRun {
    const Run* run;
    bool resume;  // Interrupted: `m3po train --resume DIR`.
  };
  std::vector<ToRun> todo;  // Not started or interrupted, in the sweep's order.
  int finished = 0;
  int conflicts = 0;
  int running = 0;
};

// Inspects every run and writes one line to log for each it will not start:
// "skip     NAME (finished)", "conflict NAME: DETAIL", "running  NAME: DETAIL".
Triage TriageRuns(const std::vector<Run>& runs, int epochs, std::ostream& log);

}  // namespace m3po::sweep
