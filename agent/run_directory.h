// What a run directory may hold before a new run starts in it.
#pragma once

#include <string>

namespace m3po::agent {

// Refuses (std::invalid_argument naming dir) a run directory for a new run
// that is not a directory, already holds a checkpoint (resume it instead) or
// holds any file a run does not write; a missing or empty one is fine, and so
// is one a run left before its first checkpoint.
void CheckFreshRunDirectory(const std::string& dir);

}  // namespace m3po::agent
