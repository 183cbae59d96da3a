#include "agent/policy_age.h"

#include <algorithm>
#include <stdexcept>

namespace m3po::agent {

void PolicyAgeSettings::Validate() const {
  if (edges.empty()) throw std::invalid_argument("policy-age edges: give at least one edge");
  for (size_t i = 0; i < edges.size(); ++i) {
    if (edges[i] < 2 || (i > 0 && edges[i] <= edges[i - 1])) {
      throw std::invalid_argument("policy-age edges must be strictly increasing and >= 2, got " +
                                  std::to_string(edges[i]) + " at position " + std::to_string(i + 1));
    }
  }
  if (histories < 2) throw std::invalid_argument("policy-age histories must be >= 2, got " + std::to_string(histories));
  policy_shift.Validate();
}

namespace {

// The row's steps measured: all of them if few, else `histories` drawn with replacement.
std::vector<long> Sampled(const std::vector<long>& steps, int histories, std::mt19937_64& rng) {
  if (steps.size() <= static_cast<size_t>(histories)) return steps;
  std::uniform_int_distribution<size_t> pick(0, steps.size() - 1);
  std::vector<long> out(static_cast<size_t>(histories));
  for (long& s : out) s = steps[pick(rng)];
  return out;
}

}  // namespace

std::vector<PolicyAgeRow> PolicyShiftByAge(const CollectionRecord& collection, const HeadsAt& heads_at,
                                           const PolicyAgeSettings& settings, std::mt19937_64& rng) {
  settings.Validate();
  const long n = collection.NumSteps();
  const size_t bins = settings.edges.size() + 1;
  std::vector<long> uniform, all;
  std::vector<std::vector<long>> by_age(bins);
  for (long i = 0; i < n; ++i) {
    all.push_back(i);
    if (collection.IsUniform(i)) {
      uniform.push_back(i);
      continue;
    }
    const long age = n - i;
    const size_t bin = static_cast<size_t>(std::upper_bound(settings.edges.begin(), settings.edges.end(), age) -
                                           settings.edges.begin());
    by_age[bin].push_back(i);
  }

  auto measure = [&](PolicyAgeRow row, const std::vector<long>& steps) {
    row.steps = static_cast<long>(steps.size());
    if (steps.empty()) return row;
    const std::vector<long> sampled = Sampled(steps, settings.histories, rng);
    const PolicyHeads heads = heads_at(sampled);
    if (!heads.AllFinite()) throw std::runtime_error("policy-age: pi_phi or a collector gave non-finite Gaussians");
    row.sampled = static_cast<int>(sampled.size());
    row.values = PolicyShiftOf(heads, settings.policy_shift, rng);
    row.pi_std = heads.log_std_pi.array().exp().mean();
    double shift = 0;
    long gaussian = 0;
    for (Eigen::Index i = 0; i < heads.mean_pi.rows(); ++i) {
      if (heads.uniform(i) != 0) continue;
      shift += (heads.mean_pi.row(i) - heads.mean_d.row(i)).cwiseAbs().mean();
      ++gaussian;
    }
    if (gaussian > 0) row.mean_shift = shift / static_cast<double>(gaussian);
    return row;
  };
  auto span = [n](const std::vector<long>& steps, PolicyAgeRow::Collector c) {
    PolicyAgeRow row;
    row.collector = c;
    if (!steps.empty()) {
      row.min_age = n - steps.back();
      row.max_age = n - steps.front();
    }
    return row;
  };

  std::vector<PolicyAgeRow> rows;
  rows.push_back(measure(span(uniform, PolicyAgeRow::Collector::kUniform), uniform));
  for (const std::vector<long>& steps : by_age) rows.push_back(measure(span(steps, PolicyAgeRow::Collector::kPolicy), steps));
  rows.push_back(measure(span(all, PolicyAgeRow::Collector::kAll), all));
  return rows;
}

}  // namespace m3po::agent
