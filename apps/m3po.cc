// m3po: bounds, verifier, environments and trainer of M3PO behind one command.
#include <exception>
#include <iomanip>
#include <iostream>
#include <string>

#include "agent/heap_tuning.h"
#include "apps/commands.h"

namespace {

void PrintUsage(std::ostream& out) {
  out << "m3po: model-based meta-RL with performance guarantees (Hiraoka et al., M3PO)\n\n"
         "usage: m3po <command> [options]     m3po <command> --help for its options\n\n"
         "commands:\n";
  for (const auto& c : m3po::apps::AllCommands()) {
    out << "  " << std::left << std::setw(12) << c.name << c.summary << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  m3po::agent::RetainFreedHeapMemory();
  if (argc < 2) {
    PrintUsage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(std::cout);
    return 0;
  }
  for (const auto& c : m3po::apps::AllCommands()) {
    if (name != c.name) continue;
    try {
      return c.run(m3po::apps::Args(argv + 2, argv + argc));
    } catch (const std::exception& e) {
      std::cerr << "m3po " << name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "m3po: unknown command '" << name << "'\n\n";
  PrintUsage(std::cerr);
  return 2;
}
