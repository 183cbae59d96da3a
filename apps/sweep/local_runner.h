// The local backend: every run of a sweep as its own trainer process, at most
// `jobs` at a time, each writing into its own folder with its output appended
// to train.log there. Finished runs are skipped, interrupted ones resumed.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "apps/sweep/grid.h"
#include "apps/sweep/sweep_file.h"

namespace m3po::sweep {

struct LocalSettings {
  int jobs = 1;           // Runs at once, in [1, 256]; each trainer uses one core (plus OpenMP in model fits).
  std::string trainer;    // Trainer executable, called as `trainer train ...`. Required.
  double grace_seconds = 30;  // After SIGINT/SIGTERM: how long the trainers get to stop before SIGKILL, in [0, 3600].
  // Every trainer's thread count, new or resumed, in [0, agent::kMaxThreads] (0: all cores);
  // unset: the sweep's [train] threads, or a resumed run's own. Results do not depend on it.
  std::optional<int> threads;

  // Throws std::invalid_argument naming the parameter and its range.
  void Validate() const;
};

struct LocalReport {
  int skipped = 0;     // Already finished.
  int finished = 0;    // Ran to completion now.
  int failed = 0;      // Trainer exited non-zero (recorded in the run's sweep-failed).
  int conflicts = 0;   // Folder at odds with the sweep file; not touched.
  int running = 0;     // A trainer outside this sweep holds the folder's run.lock; left to it.
  bool stopped = false;  // SIGINT/SIGTERM/SIGHUP arrived: no new runs, running ones were stopped.
  bool ok() const { return failed == 0 && conflicts == 0 && running == 0 && !stopped; }
};

// Runs the given runs (from ExpandGrid). Prints one line per start and end to
// log. A trainer exiting 0 marks its run finished (sweep-done); a non-zero
// exit or a signal is written to sweep-failed and the next attempt resumes
// from the checkpoint when there is one. On SIGINT, SIGTERM or SIGHUP no new
// run starts and the running trainers get SIGTERM (then SIGKILL after
// grace_seconds); their checkpoints let the next `sweep run` resume them.
// Throws std::runtime_error when a run folder cannot be created.
LocalReport RunLocal(const SweepFile& sweep, const std::vector<Run>& runs, const LocalSettings& settings,
                     std::ostream& log);

// The running program's executable (/proc/self/exe), for the default trainer.
std::string SelfExecutable();

}  // namespace m3po::sweep
