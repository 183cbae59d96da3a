#include "agent/run_directory.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace m3po::agent {
namespace {

// The files a run directory may hold: the trainer's own, the temporary names
// they are renamed from, and those the sweep runners add beside them
// (apps/sweep/run_status.h). A run killed before its first checkpoint starts
// again over these; anything else means the folder is not a run's.
bool IsRunFile(const std::string& name) {
  for (const std::string f : {"config.ini", "progress.csv", "estimates-study.csv", "events.log", "checkpoint.bin",
                              "train.log", "sweep-done", "sweep-failed", "run.lock"}) {
    if (name == f || name.rfind(f + ".tmp.", 0) == 0) return true;
  }
  return false;
}

}  // namespace

void CheckFreshRunDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir)) return;
  if (!fs::is_directory(dir)) throw std::invalid_argument("--out " + dir + " is not a directory");
  if (fs::exists(dir + "/checkpoint.bin")) {
    throw std::invalid_argument("--out " + dir + " already holds a run (checkpoint.bin); use --resume " + dir +
                                " or another directory");
  }
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!IsRunFile(name)) {
      throw std::invalid_argument("--out " + dir + " holds '" + name +
                                  "', which no run writes: give a new or empty directory (nothing was written)");
    }
  }
}

std::unique_ptr<common::FileLock> LockRunDirectory(const std::string& dir, bool resuming, std::string* unguarded) {
  if (!resuming) {
    CheckFreshRunDirectory(dir);
    std::filesystem::create_directories(dir);
  }
  std::unique_ptr<common::FileLock> lock;
  try {
    lock = std::make_unique<common::FileLock>(dir + "/run.lock");
  } catch (const std::system_error& e) {
    *unguarded = e.what();
    return nullptr;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("run directory " + dir + " is in use by another trainer (" + e.what() +
                             "); wait for it to end or stop it");
  }
  if (!resuming) CheckFreshRunDirectory(dir);  // Now that no other trainer can write here.
  return lock;
}

}  // namespace m3po::agent
