#include "apps/sweep/grid.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "agent/algorithm.h"

namespace m3po::sweep {

std::string FolderSafe(const std::string& text) {
  std::string s = text;
  for (char& c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == '.' || c == '_' || c == '-')) c = '-';
  }
  return s;
}

std::vector<Run> ExpandGrid(const SweepFile& sweep) {
  std::vector<Run> runs;
  std::map<std::string, std::string> k_of_folder = {{"none", "(the model-free algos' none)"}};  // FolderSafe(k) -> k.
  for (const std::string& k : sweep.k_schedules) {
    const auto [it, inserted] = k_of_folder.emplace(FolderSafe(k), k);
    if (!inserted) {
      throw std::invalid_argument(sweep.path + ": [grid] k_schedules '" + it->second + "' and '" + k +
                                  "' would share the run folders '*__" + it->first + "__*'");
    }
  }
  for (const std::string& env : sweep.envs) {
    for (const std::string& algo : sweep.algos) {
      const bool has_k = agent::FindAlgorithm(algo).model;  // No model rollouts, no k.
      const std::vector<std::string> ks = has_k ? sweep.k_schedules : std::vector<std::string>{""};
      for (const std::string& k : ks) {
        for (long seed : sweep.seeds) {
          Run r;
          r.index = static_cast<int>(runs.size());
          r.env = env;
          r.algo = algo;
          r.k_schedule = k;
          r.seed = seed;
          r.name = env + "__" + algo + "__" + (k.empty() ? "none" : FolderSafe(k)) + "__seed" + std::to_string(seed);
          r.dir = (std::filesystem::path(sweep.out) / r.name).string();
          runs.push_back(std::move(r));
        }
      }
    }
  }
  return runs;
}

const Run& FindRun(const std::vector<Run>& runs, const std::string& name, const std::string& sweep_path) {
  for (const Run& r : runs) {
    if (r.name == name) return r;
  }
  throw std::invalid_argument(sweep_path + ": no run named '" + name + "' in this sweep (m3po sweep plan lists them)");
}

std::vector<std::string> TrainArgs(const SweepFile& sweep, const Run& run, bool resume, std::optional<int> threads) {
  std::vector<std::string> a;
  if (resume) {
    a = {"train", "--resume", run.dir};
  } else {
    a = {"train", "--env", run.env, "--algo", run.algo};
    if (!run.k_schedule.empty()) {
      a.push_back("--k-schedule");
      a.push_back(run.k_schedule);
    }
    for (const std::string& s : {std::string("--seed"), std::to_string(run.seed), std::string("--epochs"),
                                 std::to_string(sweep.epochs)}) {
      a.push_back(s);
    }
    for (const auto& [key, value] : sweep.train_flags) {
      if (threads && key == "threads") continue;
      a.push_back("--" + key);
      a.push_back(value);
    }
    a.push_back("--out");
    a.push_back(run.dir);
  }
  if (threads) {
    a.push_back("--threads");
    a.push_back(std::to_string(*threads));
  }
  return a;
}

std::string ShellQuote(const std::string& arg) {
  const bool plain = !arg.empty() && arg.find_first_not_of(
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
                                         "._-/:,=+@%") == std::string::npos;
  if (plain) return arg;
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string ShellJoin(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) s += (s.empty() ? "" : " ") + ShellQuote(a);
  return s;
}

}  // namespace m3po::sweep
