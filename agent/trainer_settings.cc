#include "agent/trainer_settings.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>

#include "agent/algorithm.h"
#include "agent/k_schedule.h"
#include "bounds/theorems.h"
#include "common/ini.h"
#include "common/number_format.h"
#include "common/text.h"
#include "estimators/action_cells.h"
#include "estimators/uniform_policy.h"

namespace m3po::agent {
namespace {

[[noreturn]] void Range(const char* name, const std::string& range, const std::string& got) {
  throw std::invalid_argument(std::string("TrainerSettings.") + name + " must be " + range + ", got " + got);
}

void Between(const char* name, long v, long lo, long hi) {
  if (v < lo || v > hi) Range(name, "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", std::to_string(v));
}

// A hidden stack: at most kMaxLayers layers of widths in [1, kMaxWidth] and
// kMaxNetworkWeights hidden-to-hidden weights (the products cannot overflow: each is below 2^24).
// Returns that weight count.
long Layers(const char* name, const std::vector<int>& widths) {
  using L = TrainerLimits;
  if (static_cast<long>(widths.size()) > L::kMaxLayers) {
    Range(name, "at most " + std::to_string(L::kMaxLayers) + " layers", std::to_string(widths.size()));
  }
  long weights = 0;
  for (size_t i = 0; i < widths.size(); ++i) {
    Between(name, widths[i], 1, L::kMaxWidth);
    if (i > 0) weights += static_cast<long>(widths[i - 1]) * widths[i];
  }
  if (weights > L::kMaxNetworkWeights) {
    Range(name, "at most " + std::to_string(L::kMaxNetworkWeights) + " hidden-to-hidden weights",
          std::to_string(weights) + " (" + FormatIntList(widths) + ")");
  }
  return weights;
}

void Within(const char* name, double v, double lo, double hi, bool hi_open = false) {
  if (!(v >= lo && (hi_open ? v < hi : v <= hi))) {
    using common::FormatNumber;
    Range(name, "in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + (hi_open ? ")" : "]"), FormatNumber(v));
  }
}

// Parses one value into a field of the visited type.
struct Assign {
  const std::string& name;
  const std::string& text;

  void operator()(std::string& f) const { f = text; }
  void operator()(std::vector<int>& f) const { f = text == "default" ? std::vector<int>{} : ParseIntList(text, name); }
  template <typename T>
  void operator()(T& f) const {
    static_assert(std::is_arithmetic_v<T>);
    size_t used = 0;
    bool ok = !text.empty();
    if (ok) {
      try {
        if constexpr (std::is_floating_point_v<T>) {
          if (text == "auto") {
            f = kAutoSetting;
            used = text.size();
          } else {
            f = static_cast<T>(std::stod(text, &used));
            ok = !std::isnan(f);
          }
        } else if constexpr (std::is_unsigned_v<T>) {
          ok = text[0] != '-';
          f = static_cast<T>(std::stoull(text, &used));
        } else {
          const long long v = std::stoll(text, &used);
          if (sizeof(T) < sizeof(long long)) ok = v >= -2147483647LL && v <= 2147483647LL;
          f = static_cast<T>(v);
        }
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok || used != text.size()) {
      throw std::invalid_argument(name + " = '" + text + "' is not a valid " +
                                  (std::is_floating_point_v<T> ? "number" : "integer"));
    }
  }
};

std::string Show(const std::string& v) { return v; }
std::string Show(const std::vector<int>& v) { return v.empty() ? "default" : FormatIntList(v); }
std::string Show(unsigned long v) { return std::to_string(v); }
std::string Show(int v) { return std::to_string(v); }
std::string Show(long v) { return std::to_string(v); }
std::string Show(double v) { return std::isnan(v) ? "auto" : common::FormatNumber(v); }

// Builds before the `auto` spelling wrote SAC's automatic entropy target as
// -1e9 (any value <= -1e8 meant -|A|), so the config.ini of their runs says so;
// read it as they meant it, so that `m3po train --config` runs them again.
std::string LegacySpelling(const std::string& key, const std::string& text) {
  if (key != "target-entropy") return text;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && v <= -1e8 ? "auto" : text;
}

}  // namespace

std::vector<int> ParseIntList(const std::string& text, const std::string& name) {
  std::vector<int> out;
  for (const std::string& item : common::SplitCommaList(text, name)) {
    int v = 0;
    Assign{name, item}(v);
    out.push_back(v);
  }
  return out;
}

std::string FormatIntList(const std::vector<int>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s;
}

std::vector<double> EpsStudyResolutions(const TrainerSettings& s) {
  std::vector<double> out;
  if (s.eps_study.empty()) return out;
  for (const std::string& item : common::SplitCommaList(s.eps_study, "eps_study")) {
    double v = 0;
    Assign{"eps_study", item}(v);
    Within("eps_study", v, 1e-9, 1e9);
    out.push_back(v);
  }
  if (static_cast<int>(out.size()) > kMaxStudyResolutions) {
    Range("eps_study", "at most " + std::to_string(kMaxStudyResolutions) + " resolutions", s.eps_study);
  }
  return out;
}

envs::ModelErrorResolution EpsResolutionOf(const TrainerSettings& settings, const envs::EnvSpec& env) {
  if (std::isnan(settings.eps_resolution)) return env.model_error_resolution;
  return {settings.eps_resolution, settings.eps_resolution_per_std == 1};
}

void TrainerSettings::Validate() const {
  const Algorithm& a = FindAlgorithm(algo, "TrainerSettings.algo: ");
  if (model != "learned" && model != "oracle" && model != "oracle-reward" && model != "oracle-dynamics")
    Range("model", "learned, oracle, oracle-reward or oracle-dynamics", "'" + model + "'");
  if (model != "learned" && !a.model)
    Range("model", "learned for an algo without a model (" + algo + ")", "'" + model + "'");
  if (env.empty()) throw std::invalid_argument("TrainerSettings.env must name an environment");
  const KSchedule schedule = KSchedule::Parse(k_schedule);  // Throws naming the spec.
  // A split model pairs the true and the learned step only on one-step branches
  // (agent/model/split_oracle_model.h).
  if ((model == "oracle-reward" || model == "oracle-dynamics") && schedule.MaxK() != 1)
    Range("model", "learned or oracle with a k schedule other than fixed:1 (" + k_schedule + ")", "'" + model + "'");
  using L = TrainerLimits;
  if (schedule.MaxK() > bounds::kMaxBranchLength) {
    Range("k_schedule", "at most k = " + std::to_string(bounds::kMaxBranchLength) + " (bounds::kMaxBranchLength)",
          "'" + k_schedule + "'");
  }
  Between("threads", threads, 0, L::kMaxThreads);
  Between("epochs", epochs, 1, L::kMaxSamples);
  Between("steps_per_epoch", steps_per_epoch, 1, L::kMaxSamples);
  const long samples = static_cast<long>(epochs) * steps_per_epoch;  // Both below 2^24: no overflow.
  if (samples > L::kMaxSamples) {
    Range("epochs * steps_per_epoch", "at most " + std::to_string(L::kMaxSamples) + " environment steps",
          std::to_string(epochs) + " x " + std::to_string(steps_per_epoch) + " = " + std::to_string(samples));
  }
  Between("rollouts_per_step", rollouts_per_step, 1, L::kMaxRolloutsPerStep);
  Between("rollout_every", rollout_every, 1, L::kMaxSamples);
  Between("model_train_every", model_train_every, 1, L::kMaxSamples);
  Between("policy_updates_per_step", policy_updates_per_step, 0, L::kMaxUpdatesPerStep);
  Between("random_steps", random_steps, 0, L::kMaxSamples);
  Within("real_ratio", real_ratio, 0.0, 1.0);
  Between("model_retain_epochs", model_retain_epochs, 1, L::kMaxSamples);
  Between("model_buffer_cap", model_buffer_cap, 1, L::kMaxModelBuffer);
  Between("history_length", history_length, 1, L::kMaxHistory);
  Between("eval_every", eval_every, 1, L::kMaxSamples);
  Between("eval_episodes", eval_episodes, 1, L::kMaxEvalEpisodes);
  Within("gamma", gamma, 0.0, 1.0, true);
  Between("batch_size", batch_size, 1, L::kMaxBatch);
  Within("policy_lr", policy_lr, 1e-8, 1.0);
  Layers("policy_hidden", policy_hidden);
  Within("tau", tau, 1e-6, 1.0);
  if (std::isinf(target_entropy)) Range("target_entropy", "finite or auto", common::FormatNumber(target_entropy));
  Between("latent_size", latent_size, 1, L::kMaxLatent);
  Within("kl_weight", kl_weight, 0.0, 1e6);
  Between("encoder_hidden", encoder_hidden, 1, L::kMaxRecurrentWidth);
  Layers("encoder_product_hidden", encoder_product_hidden);
  Between("ensemble_size", ensemble_size, 1, L::kMaxEnsemble);
  Between("elites", elites, 1, L::kMaxEnsemble);
  if (elites > ensemble_size) Range("elites", "<= ensemble_size", std::to_string(elites));
  // The ensemble holds B copies of the member network: 4 x kMaxNetworkWeights floats is 256 MB,
  // about 1 GB with gradients and Adam's moments.
  const long member_weights = Layers("model_hidden", model_hidden);
  if (ensemble_size * member_weights > 4 * L::kMaxNetworkWeights) {
    Range("ensemble_size x model_hidden", "at most " + std::to_string(4 * L::kMaxNetworkWeights) +
          " hidden-to-hidden weights in all", std::to_string(ensemble_size) + " x " + std::to_string(member_weights));
  }
  Between("model_gru_hidden", model_gru_hidden, 1, L::kMaxRecurrentWidth);
  if (model_history_rewards != 0 && model_history_rewards != 1) {
    Range("model_history_rewards", "0 or 1", std::to_string(model_history_rewards));
  }
  Within("model_lr", model_lr, 1e-8, 1.0);
  Between("model_batch_size", model_batch_size, 1, L::kMaxBatch);
  Within("model_weight_decay", model_weight_decay, 0.0, 1.0);
  Within("model_holdout", model_holdout, 0.0, 0.5);
  Between("model_max_epochs", model_max_epochs, 1, L::kMaxPasses);
  Between("model_fit_rows", model_fit_rows, 1, L::kMaxSamples);
  Within("eps_m_holdout", eps_m_holdout, 0.0, 0.5);
  l2a.Validate();
  Layers("l2a_hidden", l2a.model.hidden);
  Between("l2a_meta_batch_size", l2a.model.meta_batch_size, 1, L::kMaxBatch);
  Between("l2a_past", l2a.model.past, 1, L::kMaxHistory);
  Between("l2a_future", l2a.model.future, 1, L::kMaxHistory);
  Between("l2a_max_epochs", l2a.model.max_epochs, 1, L::kMaxPasses);
  // MPPI holds samples x horizon x |A| floats of action sequences: 10^7 x 6 actions is 240 MB.
  Between("l2a_mppi_samples", l2a.mppi.samples, 1, 100000);
  Between("l2a_mppi_horizon", l2a.mppi.horizon, 1, L::kMaxHistory);
  if (static_cast<long>(l2a.mppi.samples) * l2a.mppi.horizon > 10000000) {
    Range("l2a_mppi_samples * l2a_mppi_horizon", "at most 10000000",
          std::to_string(static_cast<long>(l2a.mppi.samples) * l2a.mppi.horizon));
  }
  if (!std::isnan(eps_resolution)) Within("eps_resolution", eps_resolution, 1e-9, 1e9);
  if (eps_resolution_per_std != 0 && eps_resolution_per_std != 1) {
    Range("eps_resolution_per_std", "0 or 1", std::to_string(eps_resolution_per_std));
  }
  if (std::isnan(eps_resolution) && eps_resolution_per_std == 1) {
    Range("eps_resolution_per_std", "0 with eps_resolution = auto (the environment sets both; give a number to choose)",
          "1");
  }
  if (eps_aggregation != "joint" && eps_aggregation != "per-dim") {
    Range("eps_aggregation", "joint or per-dim", eps_aggregation);
  }
  if (!EpsStudyResolutions(*this).empty() && !a.model) {
    Range("eps_study", "empty for an algo without a model (" + algo + ": no model errors to study)", eps_study);
  }
  Within("eps_pi_resolution", eps_pi_resolution, 0.0, estimators::UniformPreTanhLaw::kMaxResolution);
  Within("eps_pi_cell", eps_pi_cell, 0.0, estimators::ActionCells::kMaxWidth);
  if (eps_pi_cell != 0.0 && eps_pi_resolution != 0.0) {
    Range("eps_pi_cell", "0 when eps_pi_resolution is set (" + common::FormatNumber(eps_pi_resolution) + ")",
          common::FormatNumber(eps_pi_cell));
  }
  if (eps_pi_reference != "collectors" && eps_pi_reference != "bc") {
    Range("eps_pi_reference", "collectors or bc", eps_pi_reference);
  }
  Between("max_nan_failures", max_nan_failures, 1, L::kMaxNanFailures);
}

std::string DescribeLimits() {
  using L = TrainerLimits;
  const auto n = [](long v) { return std::to_string(v); };
  return "limits, checked before any work: epochs x steps-per-epoch <= " + n(L::kMaxSamples) +
         " environment steps; each hidden-width list (policy-, model-, encoder-product-, l2a-hidden) at most " +
         n(L::kMaxLayers) + " layers of widths <= " + n(L::kMaxWidth) + " and " + n(L::kMaxNetworkWeights) +
         " hidden-to-hidden weights; encoder-hidden, model-gru-hidden <= " + n(L::kMaxRecurrentWidth) +
         "; latent-size <= " + n(L::kMaxLatent) + "; ensemble-size, elites <= " + n(L::kMaxEnsemble) +
         " (and ensemble-size x the member's weights <= " + n(4 * L::kMaxNetworkWeights) + ")" +
         "; eval-episodes <= " + n(L::kMaxEvalEpisodes) + "; history-length, l2a-past, l2a-future, l2a-mppi-horizon <= " +
         n(L::kMaxHistory) + "; batch-size, model-batch-size, l2a-meta-batch-size <= " + n(L::kMaxBatch) +
         "; rollouts-per-step <= " + n(L::kMaxRolloutsPerStep) + "; policy-updates-per-step <= " +
         n(L::kMaxUpdatesPerStep) + "; model-buffer-cap <= " + n(L::kMaxModelBuffer) + "; k <= " +
         n(bounds::kMaxBranchLength) + " (docs/trainer.md, Limits)";
}

std::string SettingsToIni(const TrainerSettings& settings) {
  TrainerSettings s = settings;  // VisitSettings takes a mutable reference.
  std::string text = "# m3po train: resolved settings (INI: `name = value`; feed back with --config).\n";
  VisitSettings(s, [&](const char* name, auto& field, const char* help) {
    text += "# " + std::string(help) + "\n" + name + " = " + Show(field) + "\n";
  });
  return text;
}

void LoadSettingsIni(const std::string& text, const std::string& file_name, TrainerSettings* s) {
  common::IniSyntax syntax;
  syntax.comments = "#;";
  syntax.line_form = "name = value";
  for (const common::IniEntry& e : common::ParseIni(text, file_name, syntax)) {
    try {
      ApplySetting(e.key, e.value, s);
    } catch (const std::invalid_argument& err) {
      throw std::invalid_argument(e.where + err.what());
    }
  }
}

void ApplySetting(const std::string& name, const std::string& text, TrainerSettings* s) {
  std::string key = name;
  for (char& c : key) c = c == '_' ? '-' : c;
  const std::string value = LegacySpelling(key, text);
  bool found = false;
  VisitSettings(*s, [&](const char* n, auto& field, const char*) {
    if (key == n) {
      Assign{key, value}(field);
      found = true;
    }
  });
  if (!found) throw std::invalid_argument("unknown setting '" + name + "'");
}

}  // namespace m3po::agent
