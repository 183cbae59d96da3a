// eps_pi (Definition 2, against the policies that collected D_env) split by
// the age of each step's collector: how far the current pi_phi has moved from
// the policy that acted one, ten, a hundred ... steps ago, and from the uniform
// policy of the first exploration steps. The run's eps_pi mixes all of these
// in D_env's proportions (docs/estimators.md, "eps_pi by the collector's age").
#pragma once

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "agent/data/collection_record.h"
#include "agent/estimate_study.h"
#include "estimators/policy_shift.h"

namespace m3po::agent {

struct PolicyAgeSettings {
  // Age edges in steps, strictly increasing, first >= 2: pi_phi's steps fall in
  // [1, e_1), [e_1, e_2), ..., [e_last, oldest]. A step's age is
  // D_env's size minus its insertion index: the newest step has age 1.
  std::vector<long> edges = {10, 100, 1000, 10000};
  // Steps sampled (with replacement) per row, >= 2; a row with at most this
  // many steps uses each of them once instead.
  int histories = 512;
  estimators::PolicyShiftSettings policy_shift;  // Quantile 0.95, 128 draws, resolution 0: the run's defaults.
  void Validate() const;  // Throws std::invalid_argument naming the setting (policy_shift's too).
};

struct PolicyAgeRow {
  enum class Collector { kUniform, kPolicy, kAll };
  Collector collector = Collector::kPolicy;
  long min_age = 0, max_age = 0;  // The youngest and oldest of the row's steps (0, 0 for an empty row).
  long steps = 0;                 // D_env steps in the row.
  int sampled = 0;                // Of which measured (0: the row is all nan).
  PolicyShiftValues values;
  // What sets the TV's scale, over the measured steps and action dimensions:
  // pi_phi's pre-tanh standard deviation, and |mean_pi - mean_c| of the
  // Gaussian collectors (nan on a row of uniform steps only).
  double pi_std = kNotMeasured, mean_shift = kNotMeasured;
};

// pi_phi's and the collectors' heads at D_env steps (insertion order).
using HeadsAt = std::function<PolicyHeads(const std::vector<long>& steps)>;

// Rows in this order: the uniform collector's steps, pi_phi's steps in each
// age range of settings.edges (youngest first; ranges holding no step are
// kept, with nothing measured), then every step (as the run's eps_pi samples
// them). Throws std::runtime_error if heads_at gives non-finite heads.
std::vector<PolicyAgeRow> PolicyShiftByAge(const CollectionRecord& collection, const HeadsAt& heads_at,
                                           const PolicyAgeSettings& settings, std::mt19937_64& rng);

}  // namespace m3po::agent
