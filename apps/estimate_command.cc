// m3po estimate policy-age RUN: a saved run's eps_pi split by the age of the
// policy that collected each D_env step (agent/policy_age.h), read from a copy
// of its checkpoint (agent/saved_run.h), so the run is never touched.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/live_estimator.h"
#include "agent/policy_age.h"
#include "agent/saved_run.h"
#include "agent/trainer_settings.h"
#include "apps/cli.h"

namespace m3po::apps {
namespace {

namespace a = m3po::agent;

constexpr const char* kUsage =
    "m3po estimate policy-age RUN [--edges 10,100,1000,10000] [--histories N] [--mc-samples N]\n"
    "                                [--quantile Q] [--resolution S] [--seed S] [--json]";

const char* CollectorName(a::PolicyAgeRow::Collector c) {
  switch (c) {
    case a::PolicyAgeRow::Collector::kUniform: return "uniform";
    case a::PolicyAgeRow::Collector::kPolicy: return "pi_phi";
    case a::PolicyAgeRow::Collector::kAll: return "all";
  }
  return "?";
}

// Row i's age range as the edges define it: "uniform" and "all" rows have none.
std::string RangeOf(const std::vector<long>& edges, size_t policy_row) {
  const long lo = policy_row == 0 ? 1 : edges[policy_row - 1];
  return policy_row < edges.size() ? std::to_string(lo) + "-" + std::to_string(edges[policy_row] - 1)
                                   : std::to_string(lo) + "+";
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

int RunPolicyAge(const Args& args) {
  po::options_description desc("estimate policy-age");
  const a::PolicyAgeSettings defaults;
  std::string default_edges;
  for (long e : defaults.edges) default_edges += (default_edges.empty() ? "" : ",") + std::to_string(e);
  desc.add_options()
      ("run", po::value<std::string>(), "run folder (config.ini, checkpoint.bin) of m3po, m2po or mbpo")
      ("edges", po::value<std::string>()->default_value(default_edges),
       "age edges in steps, increasing: pi_phi's steps fall in [1, e1), [e1, e2), ..., [e_last, oldest]")
      ("histories", po::value<int>()->default_value(defaults.histories),
       "steps measured per row (drawn with replacement; a row with fewer uses each once)")
      ("mc-samples", po::value<int>()->default_value(defaults.policy_shift.mc_samples), "Monte Carlo draws per step")
      ("quantile", po::value<double>()->default_value(defaults.policy_shift.quantile),
       "eps_pi's quantile over steps (Definition 2's max)")
      ("resolution", po::value<double>()->default_value(defaults.policy_shift.resolution),
       "pre-tanh jitter s (0: Definition 2 as printed; docs/estimators.md)")
      ("seed", po::value<Seed>()->default_value(Seed{0}), "the sampling and Monte Carlo generator")
      ("json", po::bool_switch(), "one JSON object per row");
  po::positional_options_description pos;
  pos.add("run", 1);
  po::variables_map vm;
  if (!ParseOrHelp(args, desc, kUsage, vm, std::cout, &pos)) return 0;
  if (!vm.count("run")) throw std::invalid_argument("give the run folder (usage: " + std::string(kUsage) + ")");
  a::PolicyAgeSettings settings;
  const std::vector<int> edges = a::ParseIntList(vm["edges"].as<std::string>(), "--edges");
  settings.edges.assign(edges.begin(), edges.end());
  settings.histories = vm["histories"].as<int>();
  settings.policy_shift.mc_samples = vm["mc-samples"].as<int>();
  settings.policy_shift.quantile = vm["quantile"].as<double>();
  settings.policy_shift.resolution = vm["resolution"].as<double>();
  settings.Validate();  // Before the run is read.

  const std::string dir = vm["run"].as<std::string>();
  a::SavedRun run(dir);
  a::Trainer& t = run.trainer();
  const a::LiveEstimator* estimator = t.estimator();
  if (estimator == nullptr) {
    throw std::invalid_argument(dir + ": --algo " + t.settings().algo +
                                " keeps no collection record (only m3po, m2po and mbpo measure eps_pi)");
  }
  a::TransitionBatch scratch;
  const a::HeadsAt heads_at = [&](const std::vector<long>& steps) {
    a::PolicyHeads heads;
    a::CollectorHeadsAt(t.d_env(), estimator->collection(), steps, t.sac(), scratch, &heads);
    return heads;
  };
  std::mt19937_64 rng(vm["seed"].as<Seed>().value);
  const std::vector<a::PolicyAgeRow> rows = a::PolicyShiftByAge(estimator->collection(), heads_at, settings, rng);

  auto range = [&](size_t i) {
    return rows[i].collector == a::PolicyAgeRow::Collector::kPolicy ? RangeOf(settings.edges, i - 1) : "";
  };
  if (vm["json"].as<bool>()) {
    for (size_t i = 0; i < rows.size(); ++i) {
      const a::PolicyAgeRow& r = rows[i];
      JsonObject j;
      j.Add("collector", CollectorName(r.collector)).Add("range", range(i)).Add("min_age", r.min_age)
          .Add("max_age", r.max_age)
          .Add("steps", r.steps).Add("sampled", r.sampled).Add("eps_pi", r.values.eps_pi)
          .Add("eps_pi_std_error", r.values.eps_pi_std_error).Add("tv_mean", r.values.tv_mean)
          .Add("tv_mean_std_error", r.values.tv_mean_std_error).Add("kl", r.values.kl)
          .Add("kl_std_error", r.values.kl_std_error).Add("pi_std", r.pi_std).Add("mean_shift", r.mean_shift);
      std::cout << j.Str() << "\n";
    }
    return 0;
  }
  const a::TrainerSettings& s = t.settings();
  std::cout << "run " << dir << ": env " << s.env << ", algo " << s.algo << ", seed " << s.seed << ", "
            << t.samples() << " D_env steps at epoch " << t.epoch() << "\n"
            << "eps_pi of pi_phi now against each step's collector, by the collector's age in steps\n"
            << "(quantile " << Num(settings.policy_shift.quantile) << ", resolution "
            << Num(settings.policy_shift.resolution) << ", " << settings.policy_shift.mc_samples
            << " draws; +- one standard error; pi std: pi_phi's pre-tanh standard deviation, |mean|: how far\n"
            << "its pre-tanh mean is from the collector's, both averaged over the steps and action dimensions)\n\n";
  std::printf("%-8s %11s %13s %7s %7s %18s %18s %20s %8s %10s\n", "from", "range", "ages", "steps", "sampled",
              "eps_pi", "mean TV", "mean KL", "pi std", "|mean|");
  for (size_t i = 0; i < rows.size(); ++i) {
    const a::PolicyAgeRow& r = rows[i];
    const std::string ages = r.steps == 0 ? "-" : std::to_string(r.min_age) + "-" + std::to_string(r.max_age);
    auto pm = [&](double v, double se) { return r.sampled == 0 ? std::string("-") : Num(v) + " +- " + Num(se); };
    std::printf("%-8s %11s %13s %7ld %7d %18s %18s %20s %8s %10s\n", CollectorName(r.collector), range(i).c_str(),
                ages.c_str(), r.steps, r.sampled,
                pm(r.values.eps_pi, r.values.eps_pi_std_error).c_str(),
                pm(r.values.tv_mean, r.values.tv_mean_std_error).c_str(),
                pm(r.values.kl, r.values.kl_std_error).c_str(), r.sampled == 0 ? "-" : Num(r.pi_std).c_str(),
                std::isnan(r.mean_shift) ? "-" : Num(r.mean_shift).c_str());
  }
  return 0;
}

}  // namespace

int RunEstimate(const Args& args) {
  static const std::vector<Command> kActions = {
      {"policy-age", "eps_pi by the age of the policy that collected each D_env step", RunPolicyAge},
  };
  return RunAction("estimate", kUsage, kActions, args);
}

}  // namespace m3po::apps
