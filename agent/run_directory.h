// What a run directory may hold before a new run starts in it.
#pragma once

#include <memory>
#include <string>

#include "common/file_lock.h"

namespace m3po::agent {

// Refuses (std::invalid_argument naming dir) a run directory for a new run
// that is not a directory, already holds a checkpoint (resume it instead) or
// holds any file a run does not write; a missing or empty one is fine, and so
// is one a run left before its first checkpoint.
void CheckFreshRunDirectory(const std::string& dir);

// The lock that makes a trainer the only one in its run directory
// (dir/run.lock, held until the returned owner is destroyed). A new run checks
// dir with CheckFreshRunDirectory and creates it; a resumed one must exist.
// Throws std::runtime_error naming dir and the holder's process id when
// another trainer is running there (a second `sweep run` on the same output
// root, two sweeps sharing one, a Slurm task submitted twice). Where the lock
// cannot be taken at all (a cluster filesystem without locks) the run goes on
// unguarded: returns null and says why in *unguarded.
std::unique_ptr<common::FileLock> LockRunDirectory(const std::string& dir, bool resuming, std::string* unguarded);

}  // namespace m3po::agent
