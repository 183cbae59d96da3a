// The verifier's instance reader (bounds/instance_io.h over bounds/json.h): any
// bytes must give an instance or std::invalid_argument, never a crash, a hang
// or another exception; an accepted instance must survive a save and reload.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "bounds/instance_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  m3po::bounds::SavedInstance saved;
  try {
    saved = m3po::bounds::InstanceFromJson(text, "fuzz.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  // Round trip: what was accepted is written and read back to the same MDP.
  const m3po::bounds::SavedInstance again =
      m3po::bounds::InstanceFromJson(m3po::bounds::InstanceToJson(saved), "again.json");
  if (again.instance.mdp.p != saved.instance.mdp.p || again.instance.k != saved.instance.k) std::abort();
  return 0;
}
