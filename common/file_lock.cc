#include "common/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace m3po::common {
namespace {

// The id in an open lock file, -1 when it has none yet.
long ReadHolder(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
  if (n <= 0) return -1;
  char* end = nullptr;
  const long pid = std::strtol(text, &end, 10);
  return pid > 0 ? pid : -1;
}

}  // namespace

FileLock::FileLock(const std::string& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "cannot open lock file " + path);
  // Holder() probes with a shared lock for a moment, and a holder writes its
  // id right after locking: a busy lock without an id is retried for a while.
  int err = 0;
  long holder = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    err = ::flock(fd_, LOCK_EX | LOCK_NB) == 0 ? 0 : errno;
    holder = err == EWOULDBLOCK ? ReadHolder(fd_) : 0;
    if (err != EWOULDBLOCK || holder > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (err != 0) {
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw std::system_error(err, std::generic_category(), "cannot lock " + path);
    throw std::runtime_error(path + " is locked by " +
                             (holder > 0 ? "process " + std::to_string(holder) : std::string("another process")));
  }
  const std::string id = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, id.data(), id.size(), 0) != static_cast<ssize_t>(id.size())) {
    const int write_err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::system_error(write_err, std::generic_category(), "cannot write lock file " + path);
  }
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  // Empty the id first, so that a reader never blames a process that has let go
  // (best effort: the lock, not the id, is what excludes).
  const int emptied = ::ftruncate(fd_, 0);
  static_cast<void>(emptied);
  ::close(fd_);  // Drops the lock.
}

long FileLock::Holder(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  long holder = 0;
  if (::flock(fd, LOCK_SH | LOCK_NB) == 0) {
    ::flock(fd, LOCK_UN);
  } else if (errno == EWOULDBLOCK) {
    holder = ReadHolder(fd);
  }  // Any other error: a filesystem without locks, where no trainer can hold one either.
  ::close(fd);
  return holder;
}

}  // namespace m3po::common
