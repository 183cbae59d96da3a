// m3po train: Algorithm 2 (M3PO) and the M2PO / PEARL baselines. Every
// TrainerSettings field is a flag of the same name; --config FILE (INI)
// sets them first and flags override it.
#include <unistd.h>

#include <map>
#include <optional>
#include <iostream>
#include <stdexcept>
#include <string>

#include "agent/result_neutral_settings.h"
#include "agent/trainer.h"
#include "agent/trainer_settings.h"
#include "apps/cli.h"
#include "common/file_io.h"
#include "common/ini.h"

namespace m3po::apps {
namespace {

namespace a = m3po::agent;

void PrintStart(const a::Trainer& t, const std::string& dir, bool resumed) {
  const a::TrainerSettings& s = t.settings();
  std::cout << (resumed ? "m3po train: resuming " : "m3po train: ") << "env " << s.env << ", algo " << s.algo
            << ", k-schedule " << s.k_schedule << ", seed " << s.seed << ", epochs " << s.epochs << " x "
            << s.steps_per_epoch << " steps";
  if (resumed) std::cout << " (from epoch " << t.epoch() << ")";
  std::cout << "\n  resolved settings: " << dir << "/config.ini\n" << std::flush;
}

}  // namespace

int RunTrain(const Args& args) {
  po::options_description desc("m3po train");
  desc.add_options()
      ("out", po::value<std::string>(), "run directory (config.ini, progress.csv, checkpoint.bin, events.log)")
      ("resume", po::value<std::string>(), "continue the run in this directory from its last checkpoint")
      ("config", po::value<std::string>(), "INI file of settings (`name = value`), applied before the flags")
      ("quiet", po::bool_switch(), "no per-epoch status line (it is also off when stdout is not a terminal)");
  po::options_description hyper("settings (defaults: docs/trainer.md; each also accepted in --config)\n" +
                                a::DescribeLimits());
  // Help shows each default as config.ini would write it.
  std::map<std::string, std::string> shown;
  for (const common::IniEntry& e : common::ParseIni(a::SettingsToIni(a::TrainerSettings()), "defaults")) {
    shown[e.key] = e.value;
  }
  shown["target-entropy"] += " (-|A|)";  // `auto`, and what it means.
  a::TrainerSettings names;
  a::VisitSettings(names, [&](const char* name, auto&, const char* help) {
    hyper.add_options()(name, po::value<std::string>(), (std::string(help) + " [" + shown[name] + "]").c_str());
  });
  desc.add(hyper);
  po::variables_map vm;
  if (!ParseOrHelp(args, desc,
                   "m3po train --env NAME --algo m3po|m2po|pearl-rnn|pearl-vanilla|sac|mbpo|l2a [--k-schedule S] [--epochs N] [--seed S] "
                   "[--config FILE] --out DIR\n       m3po train --resume DIR [--threads N]",
                   vm, std::cout)) {
    return 0;
  }
  const bool status = !vm["quiet"].as<bool>() && isatty(STDOUT_FILENO);
  std::unique_ptr<a::Trainer> trainer;
  std::string dir;
  if (vm.count("resume")) {
    dir = vm["resume"].as<std::string>();
    for (const char* opt : {"out", "config"}) {
      if (vm.count(opt)) throw std::invalid_argument(std::string("--resume takes its settings from the checkpoint; drop --") + opt);
    }
    a::TrainerSettings probe;
    std::optional<int> threads;
    a::VisitSettings(probe, [&](const char* name, auto&, const char*) {
      if (!vm.count(name)) return;
      if (!a::IsResultNeutral(name)) {
        throw std::invalid_argument(std::string("--resume takes its settings from the checkpoint; drop --") + name);
      }
    });
    if (vm.count("threads")) {
      try {
        a::ApplySetting("threads", vm["threads"].as<std::string>(), &probe);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--") + e.what());
      }
      threads = probe.threads;
    }
    trainer = a::Trainer::Resume(dir, threads);
    PrintStart(*trainer, dir, true);
  } else {
    if (!vm.count("out")) throw std::invalid_argument("--out DIR is required (or --resume DIR)");
    dir = vm["out"].as<std::string>();
    a::TrainerSettings s;
    if (vm.count("config")) {
      const std::string file = vm["config"].as<std::string>();
      std::string text;
      try {
        text = common::ReadFile(file);
      } catch (const std::runtime_error& e) {
        throw std::invalid_argument(std::string("--config: ") + e.what());
      }
      a::LoadSettingsIni(text, file, &s);
    }
    a::VisitSettings(s, [&](const char* name, auto&, const char*) {
      if (vm.count(name)) {
        try {
          a::ApplySetting(name, vm[name].as<std::string>(), &s);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(std::string("--") + e.what());
        }
      }
    });
    trainer = std::make_unique<a::Trainer>(s, dir);
    PrintStart(*trainer, dir, false);
  }
  trainer->Run(status ? &std::cout : nullptr);
  const a::ProgressLog& log = trainer->log();
  std::cout << "done: " << trainer->epoch() << " epochs, " << trainer->samples() << " samples, "
            << log.lines().size() << " evaluations\n  curves: " << log.path() << "\n  checkpoint: "
            << trainer->CheckpointPath() << "\n";
  return 0;
}

}  // namespace m3po::apps
