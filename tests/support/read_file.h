// A whole file as a string, for tests comparing outputs; "" if it cannot be read.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace m3po::testing {

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace m3po::testing
