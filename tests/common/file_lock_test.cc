#include "common/file_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include "support/error_of.h"
#include "support/temp_dir.h"

namespace m3po::common {
namespace {

using m3po::testing::ErrorOf;
using m3po::testing::TempDir;

TEST(FileLockTest, OneHolderAtATimeNamedByItsProcessId) {
  TempDir dir;
  const std::string path = dir.path() + "/run.lock";
  EXPECT_EQ(FileLock::Holder(path), 0);  // No file: nobody.
  {
    FileLock lock(path);
    EXPECT_EQ(FileLock::Holder(path), ::getpid());
    const std::string err = ErrorOf<std::runtime_error>([&] { FileLock second(path); });
    EXPECT_NE(err.find(path + " is locked by process " + std::to_string(::getpid())), std::string::npos) << err;
  }
  EXPECT_EQ(FileLock::Holder(path), 0);  // Released with its owner; the file stays.
  EXPECT_TRUE(std::filesystem::exists(path));
  FileLock again(path);
  EXPECT_EQ(FileLock::Holder(path), ::getpid());
}

// A holder killed with SIGKILL leaves no lock behind: the kernel drops it.
TEST(FileLockTest, AKilledHolderLeavesNoStaleLock) {
  TempDir dir;
  const std::string path = dir.path() + "/run.lock";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    FileLock lock(path);
    ::pause();
    ::_exit(0);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (FileLock::Holder(path) != child && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(FileLock::Holder(path), child);
  EXPECT_NE(ErrorOf<std::runtime_error>([&] { FileLock mine(path); }).find("process " + std::to_string(child)), std::string::npos);
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_EQ(FileLock::Holder(path), 0);
  FileLock mine(path);
  EXPECT_EQ(FileLock::Holder(path), ::getpid());
}

// A file that cannot be opened or locked is a std::system_error naming it,
// which callers tell apart from a lock another process holds.
TEST(FileLockTest, AFileThatCannotBeLockedIsASystemErrorNamingIt) {
  const std::string err = ErrorOf<std::system_error>([] { FileLock lock("/nonexistent/dir/run.lock"); });
  EXPECT_NE(err.find("cannot open lock file /nonexistent/dir/run.lock"), std::string::npos) << err;
  TempDir dir;
  std::filesystem::create_directories(dir.path() + "/run.lock");
  EXPECT_NE(ErrorOf<std::system_error>([&] { FileLock lock(dir.path() + "/run.lock"); }).find("cannot open lock file"),
            std::string::npos);
  EXPECT_EQ(FileLock::Holder(dir.path() + "/run.lock"), 0);
}

}  // namespace
}  // namespace m3po::common
