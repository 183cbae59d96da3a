// The m3po subcommands. Each lives in its own *_command.cc, parses its own
// flags with Boost.Program_options and returns the process exit code.
#pragma once

#include <string>
#include <vector>

namespace m3po::apps {

using Args = std::vector<std::string>;  // Arguments after the subcommand name.

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const Args& args);
};

// Every subcommand, in the order `m3po --help` lists them.
const std::vector<Command>& AllCommands();

int RunBounds(const Args& args);
int RunChooseK(const Args& args);
int RunTrain(const Args& args);
int RunEnv(const Args& args);
int RunVerify(const Args& args);
int RunEstimate(const Args& args);
int RunPlot(const Args& args);
int RunSweep(const Args& args);

}  // namespace m3po::apps
