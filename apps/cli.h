// Shared plumbing for the subcommands: option parsing with clear errors, and
// a small JSON object writer for --json output.
#pragma once

#include <boost/program_options.hpp>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/commands.h"

namespace m3po::apps {

namespace po = boost::program_options;

// Parses args against desc. Flags must be spelled in full (no guessing from a
// prefix) and positional arguments are refused unless `positional` names them.
// Returns false when --help was asked for, after printing usage and desc to out.
bool ParseOrHelp(const Args& args, const po::options_description& desc, const std::string& usage,
                 po::variables_map& vm, std::ostream& out,
                 const po::positional_options_description* positional = nullptr);

// A command made of actions (`m3po env list`, `m3po plot curves`, ...): runs the action named by
// args[0] on the arguments after it. No arguments prints usage and the actions to stderr (exit 2),
// --help prints them to stdout (exit 0); an unknown name throws, listing the actions.
int RunAction(const std::string& command, const std::string& usage, const std::vector<Command>& actions,
              const Args& args);

// A seed flag's value: a decimal integer in [0, 2^64), read strictly (Boost's
// own reading of an unsigned type turns "-1" into 2^64 - 1).
struct Seed {
  std::uint64_t value = 0;
};
void validate(boost::any& out, const std::vector<std::string>& values, Seed*, int);
std::ostream& operator<<(std::ostream& out, const Seed& seed);

// One flat JSON object, keys in insertion order.
class JsonObject {
 public:
  JsonObject& Add(const std::string& key, double value);
  JsonObject& Add(const std::string& key, long value);
  JsonObject& Add(const std::string& key, int value) { return Add(key, static_cast<long>(value)); }
  JsonObject& Add(const std::string& key, bool value);
  JsonObject& Add(const std::string& key, const std::string& value);
  JsonObject& Add(const std::string& key, const char* value) { return Add(key, std::string(value)); }
  JsonObject& AddRaw(const std::string& key, const std::string& json);
  std::string Str() const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};

// A number with 17 significant digits (round-trips a double); non-finite as null.
std::string JsonNumber(double x);

}  // namespace m3po::apps
