// An exclusive lock on a file for as long as its owner lives: one process per
// run folder.
#pragma once

#include <string>

namespace m3po::common {

// flock(2) on path, held from construction to destruction. The kernel drops it
// when the process ends, however it ends (a crash, SIGKILL, a Slurm time
// limit), so a lock is never left behind; the file itself stays and holds the
// holder's process id for messages. Advisory: it excludes only processes that
// also take it.
class FileLock {
 public:
  // Creates path if missing and locks it, writing this process's id into it.
  // Throws std::runtime_error naming path (and the holder's process id when
  // known) when another process, or another FileLock here, holds it, and
  // std::system_error (a std::runtime_error too) naming path when the file
  // cannot be opened, locked or written (a filesystem without locks, say).
  explicit FileLock(const std::string& path);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  // The process id written by the holder of path's lock: 0 when nobody holds it
  // (or path does not exist, or its filesystem has no locks), -1 when it is held
  // but no id has been written yet.
  static long Holder(const std::string& path);

 private:
  int fd_ = -1;
};

}  // namespace m3po::common
