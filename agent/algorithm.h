// The learners `m3po train --algo` runs and what each is made of: one table,
// read by the trainer (which parts to build), the settings' validation and
// the sweep files (which algorithms take a k schedule). Header-only, so the
// sweep layer can read it without linking the agent.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace m3po::agent {

struct Algorithm {
  // The policy's context encoder (agent/policy/context_encoder.h), or none: pi(a | o).
  enum class Encoder { kNone, kGru, kProduct };
  std::string_view name;
  bool model;       // Learns a dynamics model and trains on branched rollouts (D_model; k applies).
  bool meta_model;  // That model reads the history (the GRU meta-model of section 6), else (o, a) only.
  Encoder encoder;
  std::string_view summary;
  bool planner = false;  // Acts by MPC on its own meta-learned model, with no SAC policy (agent/l2a_controller.h).
};

inline constexpr std::array<Algorithm, 7> kAlgorithms = {{
    {"m3po", true, true, Algorithm::Encoder::kGru,
     "Algorithm 2: meta-model + branched meta-rollouts + SAC with a recurrent context encoder"},
    {"m2po", true, false, Algorithm::Encoder::kGru, "M3PO with the non-adaptive MLP ensemble on (o, a) (A.13)"},
    {"pearl-rnn", false, false, Algorithm::Encoder::kGru,
     "no model: SAC with the recurrent context encoder on D_env (A.9, PEARL with RNN-traj)"},
    {"pearl-vanilla", false, false, Algorithm::Encoder::kProduct,
     "no model: SAC with PEARL's product-of-Gaussians context encoder (Rakelly et al. 2019)"},
    {"sac", false, false, Algorithm::Encoder::kNone, "plain SAC, pi(a | o) (Haarnoja et al. 2018)"},
    {"mbpo", true, false, Algorithm::Encoder::kNone,
     "MBPO: MLP ensemble on (o, a) + branched rollouts + plain SAC (Janner et al. 2019)"},
    {"l2a", false, false, Algorithm::Encoder::kNone,
     "L2A / GrBAL: MAML-trained dynamics model adapted on the last M steps + MPPI (Nagabandi et al. 2019, A.10)",
     true},
}};

// Other names accepted for an algorithm: `pearl` was pearl-rnn's name before
// pearl-vanilla existed, and the runs and sweep files of that time use it.
inline constexpr std::array<std::pair<std::string_view, std::string_view>, 1> kAlgorithmAliases = {{
    {"pearl", "pearl-rnn"},
}};

// "m3po | m2po | pearl-rnn | ...".
inline std::string AlgorithmNames() {
  std::string s;
  for (const Algorithm& a : kAlgorithms) s += (s.empty() ? "" : " | ") + std::string(a.name);
  return s;
}

// The row called name (or an alias of it); throws std::invalid_argument
// "<where>'name' is not one of ...".
inline const Algorithm& FindAlgorithm(std::string_view name, const std::string& where = "algo: ") {
  for (const auto& [alias, target] : kAlgorithmAliases)
    if (name == alias) name = target;
  for (const Algorithm& a : kAlgorithms)
    if (a.name == name) return a;
  throw std::invalid_argument(where + "'" + std::string(name) + "' is not one of " + AlgorithmNames() +
                              " (or pearl, the old name of pearl-rnn)");
}

}  // namespace m3po::agent
