// The estimator study (docs/estimators.md, "Resolution and aggregation"): each
// epoch, the model errors eps_m, eps_m' and E_j re-measured at several
// smoothing resolutions s, each in target units and as s times every output's
// standard deviation, with both aggregations over the outputs (joint Monte
// Carlo TV, per-dim closed-form upper bound), and eps_pi at s in pre-tanh
// action units (estimators/policy_shift.h). They reuse the run's own rows,
// the elites' predictions there, the depth probe's rollouts and the policy
// heads on eps_pi's histories, so that the settings are compared on the same
// data (paired) and only the smoothed TV is recomputed; they draw from a
// generator of their own, so training and the run's estimates are the same
// with or without the study.
#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "agent/depth_probe.h"
#include "agent/estimates.h"
#include "common/csv_log.h"
#include "estimators/model_error.h"
#include "estimators/policy_shift.h"

namespace m3po::agent {

// The elites' Gaussians (r, o' - o) on some D_env rows, and the real targets.
struct ElitePredictions {
  std::vector<Eigen::MatrixXd> means, log_stds;
  Eigen::MatrixXd target;
  bool empty() const { return means.empty(); }
};

// Ensemble error (Definition 1 with the elites' uniform mixture as p_theta,
// estimators/ensemble_error.h) of the predictions at one setting.
estimators::ModelErrorEstimate ModelErrorOf(const ElitePredictions& p, const estimators::ModelErrorSettings& settings,
                                            std::mt19937_64& rng);

// pi_phi's and the collectors' pre-tanh Gaussian heads on eps_pi's sampled
// D_env steps (rows x action dims), and which rows the uniform policy collected.
struct PolicyHeads {
  Eigen::MatrixXd mean_pi, log_std_pi, mean_d, log_std_d;
  Eigen::VectorXi uniform;
  bool empty() const { return mean_pi.size() == 0; }
  bool AllFinite() const {
    return mean_pi.allFinite() && log_std_pi.allFinite() && mean_d.allFinite() && log_std_d.allFinite();
  }
};

// eps_pi as the run reports it: the TV's quantile over histories (Definition
// 2's max) with its standard error, the mean TV and the mean KL with theirs.
struct PolicyShiftValues {
  double eps_pi = kNotMeasured, eps_pi_std_error = kNotMeasured;
  double tv_mean = kNotMeasured, tv_mean_std_error = kNotMeasured;
  double kl = kNotMeasured, kl_std_error = kNotMeasured;
};

// The policy shift of the heads at one setting (resolution, quantile, draws).
// The quantile's standard error is its 95% order-statistic interval / 3.92,
// floored at 1 / mc_samples: near TV 0 or 1 the per-history Monte Carlo error
// that interval ignores is that large (estimators/gaussian.h).
PolicyShiftValues PolicyShiftOf(const PolicyHeads& heads, const estimators::PolicyShiftSettings& settings,
                                std::mt19937_64& rng);

// One setting's estimates at one epoch; nan where the run measured nothing
// (no fresh rows, no hold-out rows, no policy heads), by_depth empty without
// a depth probe. A row holds the model errors (units target or std) or eps_pi
// (units pre-tanh or action-cell, aggregation joint), the other columns nan.
struct StudyRow {
  enum class Units { kTarget, kPerStd, kPreTanh, kActionCell };
  double resolution = 0;
  // s in target units, s x each output's std over D_env, pre-tanh jitter, or
  // the width of action cells (estimators/action_cells.h).
  Units units = Units::kTarget;
  bool per_dim = false;          // The per-dim upper bound, else the joint Monte Carlo TV.
  double eps_m = kNotMeasured;
  double eps_m_std_error = kNotMeasured;
  double eps_m_prime = kNotMeasured;
  double eps_m_prime_std_error = kNotMeasured;
  std::vector<double> eps_m_prime_by_depth;
  PolicyShiftValues policy_shift;
};

// The model error over the outputs reported for the bounds: the Monte Carlo TV
// of the joint law (an estimate), or the closed-form upper bound built from the
// per-dimension TVs (TvBoundsRows; the mixture's by convexity), a bound.
inline const estimators::Summary& AggregateOverOutputs(const estimators::ModelErrorEstimate& m, bool per_dim) {
  return per_dim ? m.tv_upper : m.tv;
}

// The model-error settings of one study point: `base` (Monte Carlo draws,
// quantile) at resolution s, per output std when per_std (output_std: one
// entry per output).
estimators::ModelErrorSettings StudySetting(const estimators::ModelErrorSettings& base, double s, bool per_std,
                                            const Eigen::VectorXd& output_std);

// What one epoch's study is measured on: fresh, eps_m''s rows; holdout,
// eps_m's; depth, E_j's rollouts; heads, eps_pi's (any may be empty), and the
// run's own settings, of which only the resolution changes.
struct StudyInputs {
  Eigen::VectorXd output_std;  // One entry per model output, over D_env.
  ElitePredictions fresh, holdout;
  DepthRollouts depth;
  PolicyHeads heads;
  estimators::ModelErrorSettings model_error;
  estimators::PolicyShiftSettings policy_shift;
};

// For every resolution, the model errors for each units (target, per std) and
// aggregation (joint, per-dim), in that nesting order, then eps_pi at s in
// pre-tanh units when s <= UniformPreTanhLaw::kMaxResolution (beyond, every
// pair of policies is alike), then eps_pi in action cells of width s when
// s <= ActionCells::kMaxWidth (one cell): 6 rows per resolution up to 2, 5 up
// to 10, 4 above.
std::vector<StudyRow> MeasureStudy(const std::vector<double>& resolutions, const StudyInputs& in, std::mt19937_64& rng);

// DIR/estimates-study.csv (docs/logs.md, "The estimator study"): one line per
// study row and epoch, kept in the checkpoint like progress.csv.
class StudyLog : public common::CsvLog {
 public:
  static std::string Header();
  static std::string Format(long samples, int epoch, const StudyRow& row);

  explicit StudyLog(std::string path) : CsvLog(std::move(path), Header(), "estimates_study") {}
  void Append(long samples, int epoch, const std::vector<StudyRow>& rows);
};

}  // namespace m3po::agent
