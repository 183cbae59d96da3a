#include "agent/estimate_study.h"

#include <algorithm>

#include "common/number_format.h"
#include "estimators/action_cells.h"
#include "estimators/ensemble_error.h"
#include "estimators/uniform_policy.h"

namespace m3po::agent {

estimators::ModelErrorEstimate ModelErrorOf(const ElitePredictions& p, const estimators::ModelErrorSettings& settings,
                                            std::mt19937_64& rng) {
  return estimators::EstimateEnsembleModelError(p.means, p.log_stds, p.target, settings, rng);
}

estimators::ModelErrorSettings StudySetting(const estimators::ModelErrorSettings& base, double s, bool per_std,
                                            const Eigen::VectorXd& output_std) {
  estimators::ModelErrorSettings e = base;
  e.resolution = s;
  e.resolution_per_dim = per_std ? Eigen::VectorXd(s * output_std) : Eigen::VectorXd();
  return e;
}

PolicyShiftValues PolicyShiftOf(const PolicyHeads& h, const estimators::PolicyShiftSettings& settings,
                                std::mt19937_64& rng) {
  const estimators::PolicyShiftEstimate p = estimators::EstimatePolicyShiftToCollectors(
      h.mean_pi, h.log_std_pi, h.mean_d, h.log_std_d, h.uniform, settings, rng);
  PolicyShiftValues v;
  v.eps_pi = p.tv.quantile;
  v.eps_pi_std_error =
      std::max((p.tv.quantile_upper - p.tv.quantile_lower) / (2.0 * estimators::kZ95), 1.0 / settings.mc_samples);
  v.tv_mean = p.tv.mean;
  v.tv_mean_std_error = p.tv.std_error;
  v.kl = p.kl.mean;
  v.kl_std_error = p.kl.std_error;
  return v;
}

std::vector<StudyRow> MeasureStudy(const std::vector<double>& resolutions, const StudyInputs& in, std::mt19937_64& rng) {
  std::vector<StudyRow> rows;
  for (double s : resolutions) {
    for (bool per_std : {false, true}) {
      const estimators::ModelErrorSettings setting = StudySetting(in.model_error, s, per_std, in.output_std);
      estimators::ModelErrorEstimate m_fresh, m_hold;
      if (!in.fresh.empty()) m_fresh = ModelErrorOf(in.fresh, setting, rng);
      if (!in.holdout.empty()) m_hold = ModelErrorOf(in.holdout, setting, rng);
      const std::vector<estimators::ModelErrorEstimate> by_depth = ErrorByDepth(in.depth, setting, rng);
      for (bool per_dim : {false, true}) {
        StudyRow r;
        r.resolution = s;
        r.units = per_std ? StudyRow::Units::kPerStd : StudyRow::Units::kTarget;
        r.per_dim = per_dim;
        if (!in.holdout.empty()) {
          r.eps_m = AggregateOverOutputs(m_hold, per_dim).mean;
          r.eps_m_std_error = AggregateOverOutputs(m_hold, per_dim).std_error;
        }
        if (!in.fresh.empty()) {
          r.eps_m_prime = AggregateOverOutputs(m_fresh, per_dim).mean;
          r.eps_m_prime_std_error = AggregateOverOutputs(m_fresh, per_dim).std_error;
        }
        for (const estimators::ModelErrorEstimate& d : by_depth) r.eps_m_prime_by_depth.push_back(AggregateOverOutputs(d, per_dim).mean);
        rows.push_back(std::move(r));
      }
    }
    for (StudyRow::Units units : {StudyRow::Units::kPreTanh, StudyRow::Units::kActionCell}) {
      const bool cells = units == StudyRow::Units::kActionCell;
      if (s > (cells ? estimators::ActionCells::kMaxWidth : estimators::UniformPreTanhLaw::kMaxResolution)) continue;
      StudyRow r;
      r.resolution = s;
      r.units = units;
      if (!in.heads.empty()) {
        estimators::PolicyShiftSettings setting = in.policy_shift;
        setting.resolution = cells ? 0.0 : s;
        setting.action_cell = cells ? s : 0.0;
        r.policy_shift = PolicyShiftOf(in.heads, setting, rng);
      }
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

namespace {

const char* UnitsName(StudyRow::Units u) {
  switch (u) {
    case StudyRow::Units::kTarget: return "target";
    case StudyRow::Units::kPerStd: return "std";
    case StudyRow::Units::kPreTanh: return "pre-tanh";
    case StudyRow::Units::kActionCell: return "action-cell";
  }
  return "?";
}

}  // namespace

std::string StudyLog::Header() {
  return "samples,epoch,resolution,units,aggregation,eps_m,eps_m_std_error,eps_m_prime,eps_m_prime_std_error,"
         "eps_m_prime_by_depth,eps_pi,eps_pi_std_error,eps_pi_tv_mean,eps_pi_tv_mean_std_error";
}

std::string StudyLog::Format(long samples, int epoch, const StudyRow& r) {
  using common::FormatNumber;
  std::string s = std::to_string(samples) + "," + std::to_string(epoch) + "," + FormatNumber(r.resolution) + "," +
                  UnitsName(r.units) + "," + (r.per_dim ? "per-dim" : "joint") + "," +
                  FormatNumber(r.eps_m) + "," + FormatNumber(r.eps_m_std_error) + "," + FormatNumber(r.eps_m_prime) +
                  "," + FormatNumber(r.eps_m_prime_std_error) + ",";
  const PolicyShiftValues& p = r.policy_shift;
  return s + common::FormatNumberList(r.eps_m_prime_by_depth, ';') + "," +
         common::FormatNumberList({p.eps_pi, p.eps_pi_std_error, p.tv_mean, p.tv_mean_std_error}, ',');
}

void StudyLog::Append(long samples, int epoch, const std::vector<StudyRow>& rows) {
  std::vector<std::string> lines;
  for (const StudyRow& r : rows) lines.push_back(Format(samples, epoch, r));
  CsvLog::Append(lines);
}

}  // namespace m3po::agent
