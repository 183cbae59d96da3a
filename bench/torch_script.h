// The PyTorch side of a benchmark: a script in bench/ run through Debian's
// /usr/bin/python3 with OpenBLAS-OpenMP on the library path (Debian's torch
// otherwise links the slow reference BLAS; docs/performance.md).
#pragma once

#include <array>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace m3po::bench {

// The script's result lines, each exactly "name value", by name; every other
// line is echoed as "  torch: ...". Empty when the script cannot run or exits
// non-zero (torch missing, say), so callers print "unavailable".
inline std::map<std::string, std::string> RunTorchScript(const std::string& script,
                                                         const std::vector<std::string>& args) {
  std::string cmd = "LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-openmp /usr/bin/python3 " + script;
  for (const std::string& a : args) cmd += " " + a;
  cmd += " 2>&1";
  std::map<std::string, std::string> out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 512> line;
  while (fgets(line.data(), line.size(), pipe)) {
    std::istringstream words(line.data());
    std::string name, value, extra;
    if (words >> name >> value && !(words >> extra)) {
      out[name] = value;
    } else {
      std::printf("  torch: %s", line.data());
    }
  }
  if (pclose(pipe) != 0) out.clear();
  return out;
}

}  // namespace m3po::bench
