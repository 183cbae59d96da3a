#include "agent/live_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agent/model/dynamics_model.h"
#include "common/seed.h"

namespace m3po::agent {
namespace {

// The elites' Gaussians on the rows of b and the targets (r, o' - o) in env units.
ElitePredictions PredictElites(DynamicsModel& model, const TransitionBatch& b) {
  const int n = b.rows(), obs_dim = static_cast<int>(b.obs.cols());
  ElitePredictions p;
  p.target.resize(n, 1 + obs_dim);
  p.target.col(0) = b.reward.cast<double>();
  p.target.rightCols(obs_dim) = (b.next_obs - b.obs).cast<double>();
  Eigen::MatrixXf mean, log_std;
  for (int e : model.elites()) {
    model.PredictMember(e, b.window, b.obs, b.action, &mean, &log_std);
    p.means.push_back(mean.cast<double>());
    p.log_stds.push_back(log_std.cast<double>());
  }
  return p;
}

// Mean |r - r_theta| (Theorem 7), r_theta the elites' mixture's mean reward.
double RewardErrorOf(const ElitePredictions& p, const estimators::RewardErrorSettings& settings) {
  Eigen::VectorXd r_pred = Eigen::VectorXd::Zero(p.target.rows());
  for (const Eigen::MatrixXd& m : p.means) r_pred += m.col(0);
  r_pred /= static_cast<double>(p.means.size());
  return estimators::EstimateRewardError(p.target.col(0), r_pred, settings).abs_error.mean;
}

// Standard deviation of each model output (r, o' - o) over D_env, floored at
// 1e-6 so that a constant output does not give a zero resolution.
Eigen::VectorXd OutputStd(const EpisodeStore& d) {
  const int od = d.obs_dim();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(1 + od), sq = sum, y(1 + od);
  for (long i = 0; i < d.NumSteps(); ++i) {
    const StepIndex s = d.StepAt(i);
    y(0) = d.Reward(s.episode, s.t);
    y.tail(od) = (d.NextObservation(s.episode, s.t) - d.Observation(s.episode, s.t)).cast<double>();
    sum += y;
    sq += y.cwiseProduct(y);
  }
  const double n = static_cast<double>(std::max<long>(d.NumSteps(), 1));
  const Eigen::VectorXd mean = sum / n;
  return (sq / n - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt().cwiseMax(1e-6);
}


BehaviourCloningSettings PiDSettings(const MetaPolicySettings& policy, const TrainerSettings& s,
                                     const EstimateSettings& es) {
  BehaviourCloningSettings bc;
  bc.policy = policy;  // pi_phi's architecture (Figure 12).
  bc.learning_rate = s.policy_lr;
  bc.kl_weight = s.kl_weight;
  bc.batch_size = es.bc_batch_size;
  return bc;
}

// The fixed estimate settings with the run's choice of pi_D.
EstimateSettings EstimateSettingsOf(const TrainerSettings& s) {
  EstimateSettings es;
  es.pi_d = s.eps_pi_reference == "bc" ? EstimateSettings::PiD::kBehaviourCloning
                                       : EstimateSettings::PiD::kCollectors;
  es.policy_shift.resolution = s.eps_pi_resolution;
  es.policy_shift.action_cell = s.eps_pi_cell;
  es.Validate();
  return es;
}

}  // namespace

bool CollectorHeadsAt(const EpisodeStore& d_env, const CollectionRecord& collection, const std::vector<long>& steps,
                      Sac& policy, TransitionBatch& scratch, PolicyHeads* heads) {
  const int n = static_cast<int>(steps.size());
  const int act_dim = d_env.layout().act_dim;
  scratch.Resize(d_env.layout(), n);
  Eigen::MatrixXf mean_pi, log_std_pi, mean_d(n, act_dim), log_std_d(n, act_dim);
  Eigen::VectorXi uniform = Eigen::VectorXi::Zero(n);
  for (int i = 0; i < n; ++i) {
    const long step = steps[static_cast<size_t>(i)];
    d_env.FillTransition(d_env.StepAt(step), scratch, i);
    uniform(i) = collection.IsUniform(step) ? 1 : 0;
    mean_d.row(i) = collection.Mean(step).transpose();
    log_std_d.row(i) = collection.LogStd(step).transpose();
  }
  policy.GaussianParams(scratch.window, scratch.obs, &mean_pi, &log_std_pi);
  *heads = {mean_pi.cast<double>(), log_std_pi.cast<double>(), mean_d.cast<double>(), log_std_d.cast<double>(),
            uniform};
  return heads->AllFinite();
}

void EstimateSettings::Validate() const {
  const auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("EstimateSettings: ") + what);
  };
  need(bc_steps >= 1, "bc_steps must be >= 1");
  need(bc_batch_size >= 1, "bc_batch_size must be >= 1");
  need(policy_histories >= 2, "policy_histories must be >= 2");
  need(model_rows >= 2, "model_rows must be >= 2");
  need(min_fresh_rows >= 2, "min_fresh_rows must be >= 2");
  policy_shift.Validate();
  model_error.Validate();
  reward_error.Validate();
  r_max.Validate();
  slope.Validate();
  depth.Validate();
}

LiveEstimator::LiveEstimator(const WindowLayout& layout, const envs::EnvSpec& env, const MetaPolicySettings& policy,
                             const TrainerSettings& settings, std::uint64_t pi_d_seed, std::uint64_t seed,
                             std::uint64_t study_seed)
    : settings_(settings),
      resolution_(EpsResolutionOf(settings, env)),
      est_settings_(EstimateSettingsOf(settings)),
      layout_(layout),
      rng_(seed),
      pi_d_(layout, env.action_low, env.action_high, PiDSettings(policy, settings, est_settings_), pi_d_seed),
      slope_window_(est_settings_.slope),
      collection_(layout.act_dim),
      study_resolutions_(EpsStudyResolutions(settings)),
      study_seed_(study_seed) {}

void LiveEstimator::RecordActing(Sac& policy, const HistoryWindows& window, const Eigen::MatrixXf& obs) {
  policy.GaussianParams(window, obs, &act_mean_, &act_log_std_);
  collection_.AppendGaussian(act_mean_.row(0).transpose(), act_log_std_.row(0).transpose());
}

// The estimates, drawing only from rng_, the estimators' own stream, so that
// measuring never changes the training run (resumes stay identical):
//   eps_pi TV (Definition 2; at eps_pi_resolution, 0 by default) between pi_phi and pi_D on
//          policy_histories sampled D_env steps,
//          quantile over histories (the max of Definition 2); KL(pi_D || pi_phi) mean logged too.
//          pi_D is, per step, the policy that collected it (kCollectors: uniform, or pi_phi's
//          Gaussian as it acted there), or one behaviour-cloned Gaussian (kBehaviourCloning:
//          bc_steps warm-started updates on all of D_env);
//   eps_m' the model's smoothed TV (model_error.h) on the D_env rows added since its last fit
//          (current policy, not trained on); nan with fewer than min_fresh_rows;
//   eps_m  the same on model_rows uniform samples of the eps_m_holdout rows of D_env (pi_D's
//          data), which no fit ever uses (IsEpsMHoldout);
//   eps_r  mean |r - r_theta| on the eps_m rows; r_max from all D_env rewards;
//   E_j    ProbeErrorByDepth from the fresh rows (the eps_m' data), j = 1..depth k_max;
//   slope  SlopeWindow over the epochs' (eps_pi, eps_m') points;
//   study  eps_m, eps_m', E_j and eps_pi again at each eps_study resolution
//          (agent/estimate_study.h), on the same rows, rollouts and heads, from a generator of its own.
//
// Why the collectors' TV may stand in for pi_D's: D_env's action law at a history h is the
// mixture pi_D(.|h) = sum_i w_i(h) pi_i(.|h) of the collecting policies, w_i(h) the chance that
// a step at h was collected by pi_i. TV is convex in each argument, so
//   TV(pi_phi(.|h), pi_D(.|h)) <= sum_i w_i(h) TV(pi_phi(.|h), pi_i(.|h)),
// and the right side is the mean over D_env's steps at h of each step's TV to its own
// collector. Averaged over sampled steps, the mean TV therefore estimates an upper bound on
// E_h TV(pi_phi, pi_D) (docs/estimators.md). The quantile is Definition 2's surrogate for the
// max and carries no such guarantee.
const Estimates& LiveEstimator::Measure(const EstimateInputs& in) {
  const EstimateSettings& es = est_settings_;
  const EpisodeStore& d_env = in.d_env;
  const long n_env = d_env.NumSteps();
  const bool by_collectors = es.pi_d == EstimateSettings::PiD::kCollectors;
  if (by_collectors && collection_.NumSteps() != n_env) {
    throw std::logic_error("LiveEstimator: the collection record holds " + std::to_string(collection_.NumSteps()) +
                           " steps, D_env " + std::to_string(n_env));
  }
  Estimates e;
  Eigen::VectorXd rewards(n_env);
  for (long i = 0; i < n_env; ++i) {
    const StepIndex s = d_env.StepAt(i);
    rewards(i) = d_env.Reward(s.episode, s.t);
  }
  e.r_max = estimators::EstimateRMax(rewards, es.r_max).r_max;

  if (!by_collectors) {
    // pi_D by maximum likelihood of D_env's actions.
    batch_.Resize(layout_, es.bc_batch_size);
    for (int g = 0; g < es.bc_steps; ++g) {
      for (int i = 0; i < es.bc_batch_size; ++i) d_env.FillTransition(d_env.Sample(rng_), batch_, i);
      const BehaviourCloningStats st = pi_d_.Update(batch_, rng_);
      if (st.applied) pi_d_fitted_ = true;
    }
  }
  PolicyHeads heads;  // Kept for the study.
  if (by_collectors ? n_env > 0 : pi_d_fitted_) {
    const int h = es.policy_histories;
    batch_.Resize(layout_, h);
    bool finite = false;
    if (by_collectors) {
      std::vector<long> steps(static_cast<size_t>(h));
      std::uniform_int_distribution<long> pick(0, n_env - 1);
      for (long& step : steps) step = pick(rng_);
      finite = CollectorHeadsAt(d_env, collection_, steps, in.policy, batch_, &heads);
    } else {
      Eigen::MatrixXf mean_pi, log_std_pi, mean_d, log_std_d;
      for (int i = 0; i < h; ++i) d_env.FillTransition(d_env.Sample(rng_), batch_, i);
      pi_d_.policy().GaussianParams(batch_.window, batch_.obs, &mean_d, &log_std_d);
      in.policy.GaussianParams(batch_.window, batch_.obs, &mean_pi, &log_std_pi);
      heads = {mean_pi.cast<double>(), log_std_pi.cast<double>(), mean_d.cast<double>(), log_std_d.cast<double>(),
               Eigen::VectorXi::Zero(h)};
      finite = heads.AllFinite();
    }
    if (finite) {
      const PolicyShiftValues p = PolicyShiftOf(heads, es.policy_shift, rng_);
      e.eps_pi = p.eps_pi;
      e.eps_pi_std_error = p.eps_pi_std_error;
      e.eps_pi_tv_mean = p.tv_mean;
      e.eps_pi_tv_mean_std_error = p.tv_mean_std_error;
      e.eps_pi_kl = p.kl;
      e.eps_pi_kl_std_error = p.kl_std_error;
    } else {
      heads = PolicyHeads();
      if (in.event) in.event("pi_phi or pi_D gave non-finite Gaussians; eps_pi not measured");
    }
  }

  study_.clear();
  if (in.model != nullptr && in.model_fitted && in.model->dynamics() != nullptr) {
    DynamicsModel& model = *in.model->dynamics();
    const bool per_std = resolution_.per_std;
    const Eigen::VectorXd output_std = per_std || !study_resolutions_.empty() ? OutputStd(d_env) : Eigen::VectorXd();
    const estimators::ModelErrorSettings error = StudySetting(es.model_error, resolution_.s, per_std, output_std);
    const bool per_dim = settings_.eps_aggregation == "per-dim";
    const long fresh = std::min<long>({in.since_fit, n_env, static_cast<long>(es.model_rows)});
    const long fresh_all = std::min<long>(in.since_fit, n_env);
    StudyInputs study;  // The rows, predictions, rollouts and heads measured here, for the study.
    ElitePredictions& fresh_pred = study.fresh;
    ElitePredictions& holdout_pred = study.holdout;
    if (fresh >= es.min_fresh_rows) {
      batch_.Resize(layout_, static_cast<int>(fresh));
      for (long i = 0; i < fresh; ++i) d_env.FillTransition(d_env.StepAt(n_env - fresh + i), batch_, static_cast<int>(i));
      fresh_pred = PredictElites(model, batch_);
      const estimators::ModelErrorEstimate m = ModelErrorOf(fresh_pred, error, rng_);
      e.eps_m_prime = AggregateOverOutputs(m, per_dim).mean;
      e.eps_m_prime_std_error = AggregateOverOutputs(m, per_dim).std_error;
      e.eps_m_prime_nll = m.nll.mean;
    }
    if (in.holdout.size() >= 2) {
      batch_.Resize(layout_, es.model_rows);
      std::uniform_int_distribution<size_t> pick(0, in.holdout.size() - 1);
      for (int i = 0; i < es.model_rows; ++i)
        d_env.FillTransition(d_env.StepAt(in.holdout[pick(rng_)]), batch_, i);
      holdout_pred = PredictElites(model, batch_);
      e.eps_r = RewardErrorOf(holdout_pred, es.reward_error);
      const estimators::ModelErrorEstimate m = ModelErrorOf(holdout_pred, error, rng_);
      e.eps_m = AggregateOverOutputs(m, per_dim).mean;
      e.eps_m_std_error = AggregateOverOutputs(m, per_dim).std_error;
      e.eps_m_nll = m.nll.mean;
    }
    DepthProbeSettings probe = es.depth;
    probe.k_max = std::max(probe.k_max, in.depth_k_max);
    study.depth = RollOutDepthProbe(d_env, n_env - fresh_all, model, probe, rng_);
    for (const estimators::ModelErrorEstimate& d : ErrorByDepth(study.depth, error, rng_))
      e.eps_m_prime_by_depth.push_back(AggregateOverOutputs(d, per_dim).mean);
    if (!study_resolutions_.empty()) {
      // A generator per measurement (D_env's size names it), so the study needs no checkpointed state.
      std::mt19937_64 study_rng(common::DeriveSeed(study_seed_, static_cast<std::uint64_t>(n_env)));
      study.output_std = output_std;
      study.heads = std::move(heads);
      study.model_error = es.model_error;
      study.policy_shift = es.policy_shift;
      study_ = MeasureStudy(study_resolutions_, study, study_rng);
    }
  }

  if (std::isfinite(e.eps_pi) && std::isfinite(e.eps_m_prime)) {
    slope_window_.Add(e.eps_pi, e.eps_m_prime, e.eps_m_prime_std_error, e.eps_pi_std_error);
    slope_points_.insert(slope_points_.end(), {e.eps_pi, e.eps_m_prime, e.eps_m_prime_std_error, e.eps_pi_std_error});
    const size_t keep = 4 * static_cast<size_t>(es.slope.capacity);
    if (slope_points_.size() > keep) slope_points_.erase(slope_points_.begin(), slope_points_.end() - keep);
  }
  const estimators::SlopeFit fit = slope_window_.Fit();
  e.slope = fit.slope;
  e.slope_std_error = fit.slope_std_error;
  previous_ = std::move(latest_);
  latest_ = std::move(e);
  return latest_;
}


void LiveEstimator::Save(common::ByteWriter& w) {
  w.Tag("estimates");
  w.Rng(rng_);
  w.Bool(pi_d_fitted_);
  w.String(pi_d_.EncodeState());
  for (Estimates* e : {&latest_, &previous_}) {
    e->VisitScalars([&](double& v) { w.Pod(v); });
    w.Vector(e->eps_m_prime_by_depth);
  }
  w.Vector(slope_points_);
  collection_.Save(w);
}

void LiveEstimator::Load(common::ByteReader& r) {
  r.Tag("estimates");
  r.Rng(rng_);
  pi_d_fitted_ = r.Bool();
  pi_d_.DecodeState(r.String(), "checkpoint (pi_D)");
  for (Estimates* e : {&latest_, &previous_}) {
    e->VisitScalars([&](double& v) { v = r.Pod<double>(); });
    e->eps_m_prime_by_depth = r.Vector<double>();
  }
  slope_points_ = r.Vector<double>();
  if (slope_points_.size() % 4 != 0) r.Fail("slope points are not (eps_pi, eps_m', two std errors) quadruples");
  slope_window_.Reset();
  for (size_t i = 0; i < slope_points_.size(); i += 4)
    slope_window_.Add(slope_points_[i], slope_points_[i + 1], slope_points_[i + 2], slope_points_[i + 3]);
  collection_.Load(r);
}

}  // namespace m3po::agent
