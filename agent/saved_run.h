// A run's saved state, read without touching its folder: the checkpoint and
// config.ini are copied into a private temporary folder and resumed there, so
// that a finished run, or one still training (its checkpoint is replaced
// atomically), can be inspected without its lock, its logs or its files.
#pragma once

#include <memory>
#include <string>

#include "agent/trainer.h"

namespace m3po::agent {

class SavedRun {
 public:
  // Throws std::invalid_argument naming dir if it holds no checkpoint.bin or
  // config.ini, and what Trainer::Resume throws on a bad checkpoint.
  explicit SavedRun(const std::string& dir);
  ~SavedRun();
  SavedRun(const SavedRun&) = delete;
  SavedRun& operator=(const SavedRun&) = delete;

  // The run as it was at its last checkpoint (its epochs are not run here).
  Trainer& trainer() { return *trainer_; }

 private:
  std::string copy_;  // The temporary folder, removed with this object.
  std::unique_ptr<Trainer> trainer_;
};

}  // namespace m3po::agent
