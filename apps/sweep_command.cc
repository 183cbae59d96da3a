// m3po sweep plan|run|run-task|collect: grids of `m3po train` runs from a
// sweep file (docs/sweeps.md). Parsing and printing only; apps/sweep/ runs.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/result_neutral_settings.h"
#include "agent/trainer_settings.h"
#include "apps/cli.h"
#include "apps/sweep/collect.h"
#include "apps/sweep/grid.h"
#include "apps/sweep/local_runner.h"
#include "apps/sweep/run_status.h"
#include "apps/sweep/slurm.h"
#include "apps/sweep/sweep_file.h"
#include "common/file_io.h"
#include "envs/registry.h"

namespace m3po::apps {
namespace {

namespace fs = std::filesystem;
namespace sw = m3po::sweep;

const char* ThreadsHelp() {
  static const std::string help = "local: every run's thread count, new or resumed, [0, " +
                                  std::to_string(m3po::agent::kMaxThreads) +
                                  "] (0: all cores; results do not depend on it); default: the file's [train] "
                                  "threads, or a resumed run's own";
  return help.c_str();
}

const char* kUsage =
    "m3po sweep plan|run|run-task|collect FILE [options]     m3po sweep <what> --help for its options";

// FILE plus the options every subcommand shares.
po::options_description CommonOptions() {
  po::options_description d("sweep");
  d.add_options()
      ("file", po::value<std::string>()->required(), "the sweep file (docs/sweeps.md)")
      ("root", po::value<std::string>(), "output root instead of the file's `out` (one folder per run below it)")
      ("trainer", po::value<std::string>(),
       "trainer executable called as `TRAINER train ...` (default: the file's `trainer`, else this m3po)");
  return d;
}

struct Loaded {
  sw::SweepFile sweep;
  std::vector<sw::Run> runs;
  std::string sweep_path;  // Absolute.
  std::string trainer;     // Absolute or a name with '/'.
};

// config.ini's values as this build writes them (sw::SettingsSpelling). A
// value this build refuses is kept as written, so that it differs from the
// sweep's; a key it does not know (a setting since removed) is dropped.
std::map<std::string, std::string> SpellAsThisBuild(const std::map<std::string, std::string>& config) {
  namespace a = m3po::agent;
  static const std::map<std::string, std::string> defaults =
      sw::KeyValues(a::SettingsToIni(a::TrainerSettings()), "the default settings");
  a::TrainerSettings s;
  std::map<std::string, std::string> refused;
  for (const auto& [key, value] : config) {
    if (!defaults.count(key)) continue;
    try {
      a::ApplySetting(key, value, &s);
    } catch (const std::invalid_argument&) {
      refused[key] = value;
    }
  }
  std::map<std::string, std::string> spelt;
  for (const auto& [key, value] : sw::KeyValues(a::SettingsToIni(s), "config.ini")) {
    if (config.count(key)) spelt[key] = refused.count(key) ? refused.at(key) : value;
  }
  return spelt;
}

// Every run's settings as this build's `m3po train` would resolve them
// ([train] config, then the [train] values, then the grid's), validated the
// way it validates them, so that a bad sweep file fails at `sweep plan` or
// before `sweep run` starts anything rather than run by run once a sweep is
// under way (runs differing only in their seed are validated once), and kept
// in each run's `settings`, so that a run folder made with other settings is
// a conflict rather than this run (sw::InspectRun).
void ResolveTrainSettings(const sw::SweepFile& sweep, std::vector<sw::Run>* runs) {
  namespace a = m3po::agent;
  a::TrainerSettings base;
  for (size_t i = 0; i < sweep.train_flags.size(); ++i) {
    const auto& [key, value] = sweep.train_flags[i];
    if (key != "config") continue;
    try {
      a::LoadSettingsIni(common::ReadFile(value, "[train] config"), value, &base);
    } catch (const std::exception& e) {
      throw std::invalid_argument(sweep.train_where[i] + e.what());
    }
  }
  for (size_t i = 0; i < sweep.train_flags.size(); ++i) {
    const auto& [key, value] = sweep.train_flags[i];
    if (key == "config") continue;
    try {
      a::ApplySetting(key, value, &base);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(sweep.train_where[i] + e.what() + " (m3po train --help lists the settings)");
    }
  }
  const std::vector<std::string>& envs = envs::EnvNames();
  std::set<std::string> checked;
  for (sw::Run& run : *runs) {
    a::TrainerSettings s = base;
    s.env = run.env;
    s.algo = run.algo;
    if (!run.k_schedule.empty()) s.k_schedule = run.k_schedule;
    s.seed = static_cast<unsigned long>(run.seed);
    s.epochs = sweep.epochs;
    if (checked.insert(run.env + "/" + run.algo + "/" + run.k_schedule).second) {
      if (std::find(envs.begin(), envs.end(), run.env) == envs.end()) {
        throw std::invalid_argument(sweep.path + ": [grid] envs: unknown environment '" + run.env +
                                    "' (m3po env list)");
      }
      try {
        s.Validate();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(sweep.path + ": run " + run.name + " (and every seed of it): " + e.what());
      }
    }
    run.settings = sw::KeyValues(a::SettingsToIni(s), run.name);
    run.spelling = SpellAsThisBuild;
  }
}

Loaded Load(const po::variables_map& vm) {
  Loaded l;
  l.sweep_path = fs::absolute(vm["file"].as<std::string>()).lexically_normal().string();
  l.sweep = sw::LoadSweepFile(vm["file"].as<std::string>());
  if (vm.count("root")) l.sweep.out = fs::absolute(vm["root"].as<std::string>()).lexically_normal().string();
  l.sweep.out = fs::absolute(l.sweep.out).lexically_normal().string();
  l.runs = sw::ExpandGrid(l.sweep);
  l.trainer = vm.count("trainer") ? vm["trainer"].as<std::string>() : l.sweep.trainer;
  // Another trainer (a different build, a test's stand-in) has its own settings to check.
  if (l.trainer.empty()) ResolveTrainSettings(l.sweep, &l.runs);
  if (l.trainer.empty()) l.trainer = sw::SelfExecutable();
  if (l.trainer.find('/') != std::string::npos) l.trainer = fs::absolute(l.trainer).lexically_normal().string();
  return l;
}

po::positional_options_description FilePositional() {
  po::positional_options_description p;
  p.add("file", 1);
  return p;
}

int RunPlan(const Args& args) {
  po::options_description desc = CommonOptions();
  desc.add_options()("commands", po::bool_switch(), "also print each run's trainer command line");
  po::variables_map vm;
  const auto pos = FilePositional();
  if (!ParseOrHelp(args, desc, "m3po sweep plan FILE [--root DIR] [--trainer PATH] [--commands]", vm, std::cout,
                   &pos)) {
    return 0;
  }
  const Loaded l = Load(vm);
  std::cout << "sweep " << l.sweep.name << " (" << l.sweep_path << "): " << l.runs.size() << " runs from "
            << l.sweep.envs.size() << " envs x " << l.sweep.algos.size() << " algos x " << l.sweep.k_schedules.size()
            << " k schedules (none for algos without a model) x " << l.sweep.seeds.size() << " seeds, " << l.sweep.epochs
            << " epochs each\n"
            << "output root: " << l.sweep.out << "\ntrainer: " << l.trainer << "\n";
  std::map<sw::RunState, int> counts;
  for (const sw::Run& r : l.runs) {
    const sw::RunStatus st = sw::InspectRun(r, l.sweep.epochs);
    ++counts[st.state];
    std::cout << std::setw(4) << r.index << "  " << std::left << std::setw(12) << sw::ToString(st.state)
              << std::right << r.name << "  (" << st.detail << ")\n";
    if (vm["commands"].as<bool>()) {
      std::cout << "        " << sw::ShellQuote(l.trainer) << " "
                << sw::ShellJoin(sw::TrainArgs(l.sweep, r, st.state == sw::RunState::kInterrupted)) << "\n";
    }
  }
  std::cout << "finished " << counts[sw::RunState::kFinished] << ", interrupted "
            << counts[sw::RunState::kInterrupted] << ", not started " << counts[sw::RunState::kNotStarted]
            << ", conflicts " << counts[sw::RunState::kConflict] << ", running " << counts[sw::RunState::kRunning]
            << "\n";
  return 0;
}

int Summarise(const sw::LocalReport& r) {
  std::cout << "done: " << r.finished << " finished now, " << r.skipped << " already finished, " << r.failed
            << (r.stopped ? " stopped or failed" : " failed") << ", " << r.conflicts << " conflicts"
            << (r.running ? ", " + std::to_string(r.running) + " running elsewhere (not finished)" : "") << "\n";
  if (r.stopped) {
    std::cerr << "m3po sweep: stopped by a signal; run the same command again to resume\n";
    return 130;
  }
  return r.ok() ? 0 : 1;
}

int RunRun(const Args& args) {
  po::options_description desc = CommonOptions();
  desc.add_options()
      ("backend", po::value<std::string>()->required(), "local (processes here) or slurm (an sbatch job array)")
      ("jobs", po::value<int>()->default_value(1), "local: runs at once, [1, 256]")
      ("grace", po::value<double>()->default_value(30), "local: seconds the trainers get to stop after Ctrl-C, [0, 3600]")
      ("threads", po::value<int>(), ThreadsHelp())
      ("dry-run", po::bool_switch(), "slurm: write the script, do not submit it")
      ("sbatch", po::value<std::string>()->default_value("sbatch"), "slurm: the sbatch executable");
  po::variables_map vm;
  const auto pos = FilePositional();
  if (!ParseOrHelp(args, desc,
                   "m3po sweep run FILE --backend local [--jobs N] [--threads T]  |  m3po sweep run FILE --backend slurm "
                   "[--dry-run]",
                   vm, std::cout, &pos)) {
    return 0;
  }
  const std::string backend = vm["backend"].as<std::string>();
  if (backend != "local" && backend != "slurm") {
    throw std::invalid_argument("--backend must be local or slurm, got '" + backend + "'");
  }
  const Loaded l = Load(vm);
  if (backend == "local") {
    if (vm["dry-run"].as<bool>()) throw std::invalid_argument("--dry-run is for --backend slurm (see m3po sweep plan)");
    sw::LocalSettings s;
    s.jobs = vm["jobs"].as<int>();
    s.grace_seconds = vm["grace"].as<double>();
    if (vm.count("threads")) s.threads = vm["threads"].as<int>();
    s.trainer = l.trainer;
    std::cout << "trainer: " << l.trainer << "\noutput root: " << l.sweep.out << "\n";
    return Summarise(sw::RunLocal(l.sweep, l.runs, s, std::cout));
  }
  if (!vm["jobs"].defaulted()) throw std::invalid_argument("--jobs is for --backend local (Slurm: [slurm] max_parallel)");
  if (vm.count("threads")) {
    throw std::invalid_argument("--threads is for --backend local (Slurm: threads in [train], cpus_per_task in [slurm])");
  }
  const sw::Triage triage = sw::TriageRuns(l.runs, l.sweep.epochs, std::cout);
  if (triage.conflicts) {
    throw std::runtime_error(std::to_string(triage.conflicts) + " run folder(s) conflict with " + l.sweep_path);
  }
  std::vector<int> todo;
  for (const sw::Triage::ToRun& t : triage.todo) todo.push_back(t.run->index);
  if (todo.empty()) {
    std::cout << "all " << l.runs.size() << " runs of " << l.sweep.name << " are finished"
              << (triage.running ? " or running" : "") << "; nothing to submit\n";
    return 0;
  }
  sw::SlurmScriptInputs in;
  in.m3po = sw::SelfExecutable();
  in.sweep_file = l.sweep_path;
  if (vm.count("root")) in.root = l.sweep.out;
  if (vm.count("trainer")) in.trainer = l.trainer;
  const std::string script = sw::WriteSlurmScript(l.sweep, sw::SlurmScript(l.sweep, l.runs, todo, in));
  std::cout << "wrote " << script << " (" << todo.size() << " array tasks of " << l.runs.size() << " runs; "
            << triage.finished << " finished"
            << (triage.running ? ", " + std::to_string(triage.running) + " running" : "") << ")\n";
  if (vm["dry-run"].as<bool>()) {
    std::cout << "dry run: not submitted; submit with: sbatch " << sw::ShellQuote(script) << "\n";
    return 0;
  }
  const std::string id = sw::SubmitSlurmScript(vm["sbatch"].as<std::string>(), script);
  std::cout << "submitted job " << id << "; task logs in " << (fs::path(l.sweep.out) / "slurm").string()
            << ", each run's output in its folder's train.log\n";
  return 0;
}

int RunTask(const Args& args) {
  po::options_description desc = CommonOptions();
  desc.add_options()
      ("index", po::value<int>(), "the run's grid index (m3po sweep plan)")
      ("run", po::value<std::string>(), "the run's name (m3po sweep plan); the Slurm script passes this")
      ("threads", po::value<int>(), ThreadsHelp());
  po::variables_map vm;
  const auto pos = FilePositional();
  if (!ParseOrHelp(args, desc, "m3po sweep run-task FILE (--index I | --run NAME) [--root DIR] [--trainer PATH] [--threads T]", vm,
                   std::cout, &pos)) {
    return 0;
  }
  if (vm.count("index") == vm.count("run")) throw std::invalid_argument("give exactly one of --index and --run");
  const Loaded l = Load(vm);
  const sw::Run* run = nullptr;
  if (vm.count("run")) {
    run = &sw::FindRun(l.runs, vm["run"].as<std::string>(), l.sweep_path);
  } else {
    const int i = vm["index"].as<int>();
    if (i < 0 || i >= static_cast<int>(l.runs.size())) {
      throw std::invalid_argument("--index must be in [0, " + std::to_string(l.runs.size() - 1) + "], got " +
                                  std::to_string(i));
    }
    run = &l.runs[i];
  }
  sw::LocalSettings s;
  s.trainer = l.trainer;
  if (vm.count("threads")) s.threads = vm["threads"].as<int>();
  return Summarise(sw::RunLocal(l.sweep, {*run}, s, std::cout));
}

// The summary as columns aligned for reading (summary.csv keeps every digit).
void PrintSummary(const sw::Summary& summary, std::ostream& out) {
  const auto cells = sw::SummaryCells(summary, [](double v) {
    std::ostringstream s;
    s << std::setprecision(6) << v;
    return s.str();
  });
  std::vector<size_t> width(cells[0].size(), 0);
  for (const auto& row : cells) {
    for (size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  out << "final results across seeds, at the largest samples every run of the group reached:\n";
  for (const auto& row : cells) {
    for (size_t i = 0; i < row.size(); ++i) {
      // env, algo and k_schedule to the left, the numbers to the right.
      out << "  " << (i < 3 ? std::left : std::right) << std::setw(static_cast<int>(width[i])) << row[i];
    }
    out << std::right << "\n";
  }
}

int RunCollect(const Args& args) {
  po::options_description desc = CommonOptions();
  desc.add_options()
      ("out", po::value<std::string>()->required(), "folder for progress.csv (all runs) and the figures")
      ("no-plots", po::bool_switch(), "write the table only")
      ("last", po::value<int>(), "the summary's lastN columns average each run's last N evaluations "
                                 "(default: the file's [collect] last, else 2)")
      ("width", po::value<int>()->default_value(800), "image width in pixels, [100, 10000]")
      ("height", po::value<int>()->default_value(600), "image height in pixels, [100, 10000]")
      ("gnuplot", po::value<std::string>()->default_value("gnuplot"), "gnuplot executable (name on PATH, or a path)");
  po::variables_map vm;
  const auto pos = FilePositional();
  if (!ParseOrHelp(args, desc, "m3po sweep collect FILE --out DIR [--root DIR] [--last N] [--no-plots]", vm, std::cout, &pos)) {
    return 0;
  }
  Loaded l = Load(vm);
  if (vm.count("last")) {
    l.sweep.last = vm["last"].as<int>();
    if (l.sweep.last < 1) throw std::invalid_argument("--last: " + std::to_string(l.sweep.last) + ", expected at least 1");
  }
  sw::CollectSettings s;
  s.out_dir = vm["out"].as<std::string>();
  s.draw = !vm["no-plots"].as<bool>();
  s.render.width = vm["width"].as<int>();
  s.render.height = vm["height"].as<int>();
  s.render.gnuplot = vm["gnuplot"].as<std::string>();
  const sw::CollectReport r = sw::Collect(l.sweep, l.runs, s);
  std::cout << "collected " << r.rows << " rows from " << r.runs_with_rows << " of " << l.runs.size() << " runs\n";
  if (!r.missing.empty()) {
    std::cout << r.missing.size() << " run(s) without rows:";
    for (const std::string& m : r.missing) std::cout << " " << m;
    std::cout << "\n";
  }
  PrintSummary(r.summary, std::cout);
  std::cout << "  wrote " << r.table << "\n";
  for (const std::string& w : r.written) std::cout << "  wrote " << w << "\n";
  for (const std::string& n : r.notes) std::cerr << "note: " << n << "\n";
  return 0;
}

}  // namespace

int RunSweep(const Args& args) {
  static const std::vector<Command> kActions = {
      {"plan", "list the runs and their state (finished, interrupted, not started)", RunPlan},
      {"run", "run the unfinished runs: --backend local [--jobs N], or --backend slurm [--dry-run]", RunRun},
      {"run-task", "one run (what each Slurm array task calls)", RunTask},
      {"collect", "every run's progress.csv in one table, and the comparison curves", RunCollect},
  };
  return RunAction("sweep", kUsage, kActions, args);
}

}  // namespace m3po::apps
