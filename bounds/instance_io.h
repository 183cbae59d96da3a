// The JSON file format of a verifier instance (docs/theory.md, "Exact
// verifier"): the finite MDP, k, and optionally which statement it breaks.
//
//   {"format": "m3po-instance-1", "k": 3, "gamma": 0.5, "r_max": 0,
//    "mu0": [S], "p": [S][A][S], "p_theta": [S][A][S],   (p[s][a][s'] = p(s'|s,a))
//    "pi": [S][A], "pi_data": [S][A], "r": [S][A], "r_theta": [S][A],
//    "theorem": "6", "form": "published", "convention": "paper", "ratio": 1.9}
//
// Numbers are written with 17 significant digits, so a loaded instance is
// bit-identical to the saved one.
#pragma once

#include <string>

#include "bounds/finite_mdp.h"

namespace m3po::bounds {

// What an instance file may ask of the exact verifier, checked when it is
// read, before any work: beyond these a single check takes minutes or more.
struct InstanceLimits {
  int max_k = 1000;
  double max_gamma = 0.9999;  // The evaluation horizon grows as log(1e-12) / log(gamma).
  long max_states = 64;
  long max_actions = 16;
};
inline constexpr InstanceLimits kInstanceLimits{};

struct SavedInstance {
  Instance instance;
  // What the instance was saved as a counterexample to; empty when not one.
  std::string theorem, form, convention;
  double ratio = 0.0;  // gap / bound when saved (informational).
};

// The JSON text of saved.
std::string InstanceToJson(const SavedInstance& saved);

// Parses text (path is used in messages only) with the strict reader of
// bounds/json.h. Throws std::invalid_argument naming the file, and the line and
// column for syntax errors or the key for missing, unknown, mis-typed,
// mis-sized, out-of-limit (kInstanceLimits) or invalid entries; the instance is
// validated (FiniteMdp::Validate).
SavedInstance InstanceFromJson(const std::string& text, const std::string& path);

// Writes to path + ".tmp" and renames it over path, so a reader never sees a
// half-written file. Throws std::runtime_error naming the path on I/O failure.
void SaveInstance(const SavedInstance& saved, const std::string& path);

// Reads and parses path (a regular file of at most JsonLimits::max_bytes);
// throws std::invalid_argument / std::runtime_error naming the file.
SavedInstance LoadInstance(const std::string& path);

}  // namespace m3po::bounds
