#include "apps/cli.h"
#include "common/number_format.h"
#include "common/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace m3po::apps {

bool ParseOrHelp(const Args& args, const po::options_description& desc, const std::string& usage,
                 po::variables_map& vm, std::ostream& out,
                 const po::positional_options_description* positional) {
  po::options_description all;
  all.add(desc);
  all.add_options()("help,h", "show this help");
  const po::positional_options_description none;
  auto parser = po::command_line_parser(args).options(all).style(po::command_line_style::default_style &
                                                                  ~po::command_line_style::allow_guessing);
  parser.positional(positional ? *positional : none);
  po::store(parser.run(), vm);
  if (vm.count("help")) {
    out << "usage: " << usage << "\n\n" << all << "\n";
    return false;
  }
  po::notify(vm);
  return true;
}

int RunAction(const std::string& command, const std::string& usage, const std::vector<Command>& actions,
              const Args& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::ostream& out = args.empty() ? std::cerr : std::cout;
    size_t width = 0;
    for (const Command& a : actions) width = std::max(width, std::string(a.name).size());
    out << "usage: " << usage << "\n\n";
    for (const Command& a : actions) {
      out << "  " << std::left << std::setw(static_cast<int>(width + 2)) << a.name << a.summary << "\n";
    }
    return args.empty() ? 2 : 0;
  }
  std::string names;
  for (const Command& a : actions) {
    if (args[0] == a.name) return a.run(Args(args.begin() + 1, args.end()));
    names += (names.empty() ? "" : ", ") + std::string(a.name);
  }
  throw std::invalid_argument("unknown " + command + " action '" + args[0] + "' (" + names + ")");
}

void validate(boost::any& out, const std::vector<std::string>& values, Seed*, int) {
  const std::string& text = po::validators::get_single_string(values);
  Seed seed;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed.value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    po::error_with_option_name e("option '%canonical_option%': '%value%' is not a decimal integer in [0, 2^64)");
    e.set_substitute("value", text);
    throw e;
  }
  out = seed;
}

std::ostream& operator<<(std::ostream& out, const Seed& seed) { return out << seed.value; }

std::string JsonNumber(double x) { return std::isfinite(x) ? common::FormatNumber(x) : "null"; }

JsonObject& JsonObject::Add(const std::string& key, double value) {
  return AddRaw(key, JsonNumber(value));
}
JsonObject& JsonObject::Add(const std::string& key, long value) {
  return AddRaw(key, std::to_string(value));
}
JsonObject& JsonObject::Add(const std::string& key, bool value) {
  return AddRaw(key, value ? "true" : "false");
}
JsonObject& JsonObject::Add(const std::string& key, const std::string& value) {
  return AddRaw(key, common::QuoteJson(value));
}
JsonObject& JsonObject::AddRaw(const std::string& key, const std::string& json) {
  fields_.emplace_back(key, json);
  return *this;
}

std::string JsonObject::Str() const {
  std::ostringstream s;
  s << "{";
  for (size_t i = 0; i < fields_.size(); ++i) {
    s << (i ? ", " : "") << common::QuoteJson(fields_[i].first) << ": " << fields_[i].second;
  }
  s << "}";
  return s.str();
}

}  // namespace m3po::apps
