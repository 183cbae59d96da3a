#include "agent/saved_run.h"

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace m3po::agent {
namespace fs = std::filesystem;

SavedRun::SavedRun(const std::string& dir) {
  for (const char* name : {"checkpoint.bin", "config.ini"}) {
    if (!fs::is_regular_file(fs::path(dir) / name)) {
      throw std::invalid_argument(dir + ": no " + std::string(name) + " there (not a run folder, or no epoch finished)");
    }
  }
  std::string tmpl = (fs::temp_directory_path() / "m3po-run-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary folder like " + tmpl);
  copy_ = tmpl;
  try {
    for (const char* name : {"checkpoint.bin", "config.ini"}) fs::copy_file(fs::path(dir) / name, fs::path(copy_) / name);
    trainer_ = Trainer::Resume(copy_);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove_all(copy_, ignored);
    // Name the run's folder, not the copy's.
    std::string what = e.what();
    for (size_t at = what.find(copy_); at != std::string::npos; at = what.find(copy_, at + dir.size()))
      what.replace(at, copy_.size(), dir);
    throw std::runtime_error(what);
  }
}

SavedRun::~SavedRun() {
  trainer_.reset();  // Releases the copy's lock and files before they are removed.
  std::error_code ignored;  // A destructor must not throw; a leftover folder in the temporary folder is harmless.
  fs::remove_all(copy_, ignored);
}

}  // namespace m3po::agent
