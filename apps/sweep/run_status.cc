#include "apps/sweep/run_status.h"

#include <filesystem>
#include <stdexcept>

#include "agent/result_neutral_settings.h"
#include "common/csv.h"
#include "common/file_io.h"
#include "common/file_lock.h"
#include "common/ini.h"

namespace m3po::sweep {
namespace {

namespace fs = std::filesystem;

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}


// Fills st's rows, last_epoch and last_samples from dir's progress.csv and
// returns them as one phrase; *note gets why an unreadable file was not read.
std::string ReadProgress(const fs::path& dir, RunStatus* st, std::string* note) {
  if (fs::exists(dir / kProgressFile)) {
    try {
      const common::CsvTable t = common::ReadCsv((dir / kProgressFile).string());
      st->rows = static_cast<long>(t.rows.size());
      if (!t.rows.empty()) {
        const int last = static_cast<int>(t.rows.size()) - 1;
        st->last_epoch = static_cast<long>(t.Number(last, t.Column("epoch")));
        st->last_samples = static_cast<long>(t.Number(last, t.Column("samples")));
      }
    } catch (const std::exception& e) {
      *note = std::string(" (progress.csv unreadable: ") + e.what() + ")";
    }
  }
  return st->rows > 0 ? "progress.csv: " + std::to_string(st->rows) + " rows, last at epoch " +
                            std::to_string(st->last_epoch) + ", samples " + std::to_string(st->last_samples)
                      : "no progress rows yet";
}

}  // namespace

std::string ToString(RunState state) {
  switch (state) {
    case RunState::kNotStarted: return "not-started";
    case RunState::kInterrupted: return "interrupted";
    case RunState::kFinished: return "finished";
    case RunState::kConflict: return "conflict";
    case RunState::kRunning: return "running";
  }
  return "?";
}

std::map<std::string, std::string> KeyValues(const std::string& text, const std::string& name) {
  std::map<std::string, std::string> kv;
  for (const common::IniEntry& e : common::ParseIni(text, name)) kv[e.key] = e.value;
  return kv;
}

std::map<std::string, std::string> ReadKeyValues(const std::string& path) {
  return KeyValues(common::ReadFile(path), path);
}

RunStatus InspectRun(const Run& run, int epochs) {
  RunStatus st;
  const fs::path dir(run.dir);
  if (const long holder = common::FileLock::Holder((dir / kLockFile).string()); holder != 0) {
    st.state = RunState::kRunning;
    std::string note;
    const std::string rows = ReadProgress(dir, &st, &note);
    st.detail = "a trainer is running in it now (" +
                (holder > 0 ? "process " + std::to_string(holder) : std::string("process id not yet written")) +
                "); left to it; " + rows + note;
    return st;
  }
  if (fs::exists(dir / kFailedFile)) st.failure = Trim(common::ReadFile((dir / kFailedFile).string()));

  long steps_per_epoch = -1;
  if (fs::exists(dir / kConfigFile)) {
    const auto kv = ReadKeyValues((dir / kConfigFile).string());
    const std::map<std::string, std::string> want = {{"env", run.env},
                                                     {"algo", run.algo},
                                                     {"k-schedule", run.k_schedule},
                                                     {"seed", std::to_string(run.seed)},
                                                     {"epochs", std::to_string(epochs)}};
    const std::string remedy = " (use another out folder, or remove this run folder)";
    for (const auto& [key, value] : want) {
      if (key == "k-schedule" && run.k_schedule.empty()) continue;  // pearl: the trainer's default.
      const auto it = kv.find(key);
      if (it != kv.end() && it->second != value) {
        st.state = RunState::kConflict;
        st.detail = (dir / kConfigFile).string() + " has " + key + " = " + it->second + ", the sweep asks for " +
                    value + remedy;
        return st;
      }
    }
    std::string differences;
    int n_differences = 0;
    const std::map<std::string, std::string> found = run.spelling ? run.spelling(kv) : kv;
    for (const auto& [key, value] : run.settings) {
      if (agent::IsResultNeutral(key)) continue;
      const auto it = found.find(key);
      if (it == found.end() || it->second == value) continue;
      if (++n_differences <= 3) {
        differences += (differences.empty() ? "" : ", ") + key + " = " + it->second + " (the sweep: " + value + ")";
      }
    }
    if (n_differences > 0) {
      st.state = RunState::kConflict;
      st.detail = (dir / kConfigFile).string() + " has " + differences +
                  (n_differences > 3 ? " and " + std::to_string(n_differences - 3) + " more" : "") + remedy;
      return st;
    }
    const auto spe = kv.find("steps-per-epoch");
    if (spe != kv.end()) {
      try {
        steps_per_epoch = std::stol(spe->second);
      } catch (const std::exception&) {
        steps_per_epoch = -1;
      }
    }
  }

  std::string progress_note;
  const std::string rows = ReadProgress(dir, &st, &progress_note);

  if (fs::exists(dir / kDoneFile)) {
    st.state = RunState::kFinished;
    st.detail = rows;
    return st;
  }
  if (steps_per_epoch > 0 && st.last_samples >= steps_per_epoch * static_cast<long>(epochs)) {
    st.state = RunState::kFinished;
    st.detail = rows + " (finished by the last row; no " + kDoneFile + ")";
    return st;
  }
  st.state = fs::exists(dir / kCheckpointFile) ? RunState::kInterrupted : RunState::kNotStarted;
  st.detail = rows + progress_note + (st.failure.empty() ? "" : "; last attempt: " + st.failure);
  return st;
}

Triage TriageRuns(const std::vector<Run>& runs, int epochs, std::ostream& log) {
  Triage t;
  for (const Run& r : runs) {
    const RunStatus st = InspectRun(r, epochs);
    switch (st.state) {
      case RunState::kFinished:
        ++t.finished;
        log << "skip     " << r.name << " (finished)\n";
        break;
      case RunState::kConflict:
        ++t.conflicts;
        log << "conflict " << r.name << ": " << st.detail << "\n";
        break;
      case RunState::kRunning:
        ++t.running;
        log << "running  " << r.name << ": " << st.detail << "\n";
        break;
      case RunState::kNotStarted:
      case RunState::kInterrupted:
        t.todo.push_back({&r, st.state == RunState::kInterrupted});
        break;
    }
  }
  return t;
}

}  // namespace m3po::sweep
