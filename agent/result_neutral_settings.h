// The trainer's settings that never change a run's results. The model fit,
// the elites' predictions, batch sampling and the policy update give the same
// bits on any thread count (TrainerTest.OneAndTwoThreadsGiveTheSameRun), so a
// resumed run may take another thread count (`m3po train --resume DIR
// --threads N`) and a sweep does not compare these with a run folder's
// config.ini. Header-only, so the sweep layer can read it without linking the
// agent.
#pragma once

#include <algorithm>
#include <iterator>
#include <string_view>

namespace m3po::agent {

inline constexpr std::string_view kResultNeutralSettings[] = {"threads"};

// `threads`' range (0: all cores).
inline constexpr long kMaxThreads = 1024;

inline bool IsResultNeutral(std::string_view key) {
  return std::find(std::begin(kResultNeutralSettings), std::end(kResultNeutralSettings), key) !=
         std::end(kResultNeutralSettings);
}

}  // namespace m3po::agent
