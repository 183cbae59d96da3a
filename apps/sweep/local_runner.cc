#include "apps/sweep/local_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

#include "agent/result_neutral_settings.h"
#include "apps/sweep/run_status.h"
#include "common/file_io.h"

namespace m3po::sweep {
namespace {

namespace fs = std::filesystem;

volatile sig_atomic_t g_stop_signal = 0;

void OnStop(int sig) { g_stop_signal = sig; }

// Installs OnStop for SIGINT, SIGTERM and SIGHUP, restoring the previous
// handlers on destruction.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = OnStop;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &sa, &old_[i]);
  }
  ~StopSignals() {
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &old_[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  static constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[3];
};

std::string Now() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return buf;
}

// Forks and execs trainer with args, in its own process group (so a stop
// reaches every process it started), output appended to log_path.
pid_t Spawn(const std::string& trainer, const std::vector<std::string>& args, const std::string& log_path) {
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open '" + log_path + "': " + std::strerror(errno));
  std::vector<std::string> all = {trainer};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    // The child starts with default dispositions, not the sweep's handlers.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGHUP, SIG_DFL);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(trainer.c_str(), argv.data());
    const std::string msg = "m3po sweep: cannot run '" + trainer + "': " + std::strerror(errno) + "\n";
    if (::write(2, msg.data(), msg.size()) < 0) {
    }
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // Also here, so that a stop right after fork reaches the group.
  ::close(fd);
  return pid;
}

std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

struct Running {
  const Run* run;
  std::chrono::steady_clock::time_point start;
  int number;  // 1-based position among the runs started now.
};

}  // namespace

void LocalSettings::Validate() const {
  if (jobs < 1 || jobs > 256) throw std::invalid_argument("jobs must be in [1, 256], got " + std::to_string(jobs));
  if (trainer.empty()) throw std::invalid_argument("trainer: an executable is required");
  if (!(grace_seconds >= 0 && grace_seconds <= 3600)) throw std::invalid_argument("grace_seconds must be in [0, 3600]");
  if (threads && (*threads < 0 || *threads > agent::kMaxThreads)) {
    throw std::invalid_argument("threads must be in [0, " + std::to_string(agent::kMaxThreads) + "], got " +
                                std::to_string(*threads));
  }
}

std::string SelfExecutable() { return fs::read_symlink("/proc/self/exe").string(); }

LocalReport RunLocal(const SweepFile& sweep, const std::vector<Run>& runs, const LocalSettings& settings,
                     std::ostream& log) {
  settings.Validate();
  if (::access(settings.trainer.c_str(), X_OK) != 0) {
    throw std::runtime_error("trainer '" + settings.trainer + "' is not an executable file");
  }
  const Triage triage = TriageRuns(runs, sweep.epochs, log);
  LocalReport report;
  report.skipped = triage.finished;
  report.conflicts = triage.conflicts;
  report.running = triage.running;
  std::deque<Triage::ToRun> todo(triage.todo.begin(), triage.todo.end());
  const int total = static_cast<int>(todo.size());
  log << "sweep " << sweep.name << ": " << runs.size() << " runs, " << report.skipped << " finished, " << total
      << " to run, " << settings.jobs << " at a time\n"
      << std::flush;

  StopSignals signals;
  std::map<pid_t, Running> running;
  int started = 0;
  std::chrono::steady_clock::time_point stop_at{};
  bool killed = false;
  while (!todo.empty() || !running.empty()) {
    if (g_stop_signal && !report.stopped) {
      report.stopped = true;
      log << "signal " << g_stop_signal << ": stopping " << running.size() << " running trainer(s); "
          << todo.size() << " run(s) not started\n"
          << std::flush;
      for (const auto& [pid, r] : running) ::kill(-pid, SIGTERM);
      stop_at = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(settings.grace_seconds * 1000));
      todo.clear();
    }
    if (report.stopped && !killed && std::chrono::steady_clock::now() >= stop_at) {
      for (const auto& [pid, r] : running) ::kill(-pid, SIGKILL);
      killed = true;
    }
    while (!report.stopped && static_cast<int>(running.size()) < settings.jobs && !todo.empty()) {
      const auto [run, resume] = todo.front();
      todo.pop_front();
      fs::create_directories(run->dir);
      const std::vector<std::string> args = TrainArgs(sweep, *run, resume, settings.threads);
      const std::string log_path = (fs::path(run->dir) / kLogFile).string();
      {
        std::ofstream header(log_path, std::ios::app);
        header << "==== m3po sweep " << sweep.name << ", " << Now() << ": " << ShellQuote(settings.trainer) << " "
               << ShellJoin(args) << "\n";
      }
      const pid_t pid = Spawn(settings.trainer, args, log_path);
      running[pid] = Running{run, std::chrono::steady_clock::now(), ++started};
      log << "[" << started << "/" << total << "] start " << run->name << (resume ? " (resume)" : "") << "\n"
          << std::flush;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      // Polling keeps signal handling simple (no race between a check and a blocking wait).
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // Not ours.
    const Running r = it->second;
    running.erase(it);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
    char took[32];
    std::snprintf(took, sizeof took, "%.1f s", secs);
    const fs::path dir(r.run->dir);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      common::WriteFileAtomically((dir / kDoneFile).string(),
                          "finished " + Now() + "\nepochs = " + std::to_string(sweep.epochs) + "\n");
      fs::remove(dir / kFailedFile);
      ++report.finished;
      log << "[" << r.number << "/" << total << "] finished " << r.run->name << " in " << took << "\n";
    } else {
      common::WriteFileAtomically((dir / kFailedFile).string(), DescribeExit(status) + " at " + Now() + "\n");
      ++report.failed;
      log << "[" << r.number << "/" << total << "] " << (report.stopped ? "stopped " : "FAILED ") << r.run->name
          << " (" << DescribeExit(status) << ", " << took << "), see " << (dir / kLogFile).string() << "\n";
    }
    log << std::flush;
  }
  return report;
}

}  // namespace m3po::sweep
