#include "agent/trainer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <Eigen/Core>

#include "agent/algorithm.h"
#include "agent/memory_plan.h"
#include "agent/model_factory.h"
#include "agent/run_directory.h"
#include "agent/trainer_wiring.h"
#include "agent/model/dynamics_model.h"
#include "common/file_io.h"
#include "common/seed.h"
#include "envs/registry.h"
#include "estimators/ensemble_error.h"

namespace m3po::agent {
namespace {

constexpr int kRolloutBatch = 4096;  // Rows per model call in branched rollouts.

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string Duration(double seconds) {
  char buf[32];
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  }
  return buf;
}

}  // namespace

bool IsEpsMHoldout(long step, double share) {
  // Consecutive indices map to independent-looking uniforms.
  return static_cast<double>(common::SplitMix64(static_cast<std::uint64_t>(step)) >> 11) * 0x1.0p-53 < share;
}

Trainer::Trainer(const TrainerSettings& settings, const std::string& out_dir) : Trainer(settings, out_dir, false) {}

Trainer::Trainer(const TrainerSettings& settings, const std::string& out_dir, bool resuming)
    : settings_((settings.Validate(), settings)),
      dir_(out_dir),
      lock_(LockRunDirectory(dir_, resuming, &unguarded_)),  // Before anything is built or written.
      schedule_(KSchedule::Parse(settings.k_schedule)),
      env_(envs::MakeEnv(settings.env)),
      // Without a context encoder or meta-model nothing reads the history: one-step windows.
      // l2a's window is the M steps its model adapts on.
      layout_(LayoutOf(*env_, FindAlgorithm(settings.algo).planner ? settings.l2a.model.past
                              : UsesHistory()                       ? settings.history_length
                                                                    : 1)),
      d_env_(layout_),
      d_model_(d_env_, ModelCapacity(settings, schedule_)),
      log_(out_dir + "/progress.csv"),
      rng_(common::DeriveSeed(settings.seed, 2)),
      guard_(settings.max_nan_failures, [this](const std::string& what) { Event(what); }, out_dir) {
  // Eigen's OpenMP GEMM threads cost more than they gain on these batch
  // sizes (SAC updates measured ~6x slower on 2 busy cores); the model's
  // ensemble parallelises over members and a SAC update over pairs of
  // networks instead (settings.threads).
  Eigen::setNbThreads(1);
  CheckMemory(PlanMemory(settings_, layout_, UsesModel() ? d_model_.capacity() : 0), settings_,
              AvailableMemoryBytes());
  if (!UsesModel() && settings_.k_schedule != TrainerSettings().k_schedule) {
    throw std::invalid_argument("--k-schedule has no effect with --algo " + settings_.algo + " (no model rollouts)");
  }
  sac_ = std::make_unique<Sac>(layout_, env_->Spec().action_low, env_->Spec().action_high, MakeSacSettings(settings_),
                               common::DeriveSeed(settings_.seed, 1));
  if (UsesModel()) {
    model_ = MakeRolloutModel(settings_, layout_, common::DeriveSeed(settings_.seed, 3));
    const envs::Env* env = env_.get();
    rollout_ = std::make_unique<BranchedRollout>(
        layout_, kRolloutBatch, [env](const Eigen::VectorXf& o) { return env->IsTerminal(o.cast<double>()); });
    // Measured from their own generator, so that measuring never changes training.
    estimator_ = std::make_unique<LiveEstimator>(layout_, env_->Spec(), MakeSacSettings(settings_).policy, settings_,
                                                 common::DeriveSeed(settings_.seed, 4), common::DeriveSeed(settings_.seed, 5),
                                                 common::DeriveSeed(settings_.seed, 7));
    if (!EpsStudyResolutions(settings_).empty()) study_log_ = std::make_unique<StudyLog>(out_dir + "/estimates-study.csv");
  }
  if (FindAlgorithm(settings_.algo).planner) {
    l2a_ = std::make_unique<L2aController>(settings_.l2a, layout_, env_->Spec().action_low, env_->Spec().action_high,
                                           common::DeriveSeed(settings_.seed, 6));
    l2a_->ResetNominal(&nominal_);
    eval_nominals_.assign(settings_.eval_episodes, nominal_);
  }
  evaluator_ = std::make_unique<PolicyEvaluator>(settings_.env, settings_.eval_episodes, layout_);
  batch_.Resize(layout_, settings_.batch_size);
  act_window_.Resize(layout_, 1);
  act_obs_.setZero(1, layout_.obs_dim);
  act_action_.setZero(1, layout_.act_dim);
  env_action_.setZero(layout_.act_dim);
  decision_ = Decide();
  if (!resuming) {
    common::WriteFileAtomically(dir_ + "/config.ini", SettingsToIni(settings_));
    common::WriteFileAtomically(dir_ + "/events.log", "");
    last_good_sac_ = sac_->EncodeState();
    if (model_) last_good_model_ = model_->EncodeState();
  }
}

Trainer::~Trainer() = default;

bool Trainer::UsesModel() const { return FindAlgorithm(settings_.algo).model; }

bool Trainer::UsesHistory() const {
  const Algorithm& a = FindAlgorithm(settings_.algo);
  return a.encoder != Algorithm::Encoder::kNone || a.meta_model;
}

void Trainer::Event(const std::string& what) {
  std::ofstream out(dir_ + "/events.log", std::ios::app);
  out << "epoch " << epoch_ << ", samples " << samples() << ": " << what << "\n";
}

void Trainer::StartEpisode() {
  const Eigen::VectorXd o0 = env_->Reset(common::DeriveSeed(settings_.seed, 1000000 + episodes_started_));
  ++episodes_started_;
  d_env_.BeginEpisode(o0.cast<float>());
  episode_open_ = true;
  if (l2a_) l2a_->ResetNominal(&nominal_);
}

void Trainer::Run(std::ostream* status, int max_epochs) {
  session_start_ = std::chrono::steady_clock::now();
  if (!lock_) Event("not guarded by run.lock (" + unguarded_ + "): keep other trainers out of this folder");
  for (int done = 0; epoch_ < settings_.epochs && (max_epochs < 0 || done < max_epochs); ++done) RunEpoch(status);
}

void Trainer::RunEpoch(std::ostream* status) {
  const auto start = std::chrono::steady_clock::now();
  times_ = EpochTimes();
  decision_ = Decide();
  for (int s = 0; s < settings_.steps_per_epoch; ++s) EnvStep();
  ++epoch_;
  const auto ck = std::chrono::steady_clock::now();
  SaveCheckpoint();
  times_.checkpoint = Seconds(ck);
  if (status) {
    const double secs = Seconds(start);
    const double ret = log_.lines().empty() ? kNotMeasured : last_return_;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "epoch %d/%d  samples %ld  return %.2f  model loss %.4g  k %d  %.0f steps/s  ETA %s", epoch_,
                  settings_.epochs, samples(), ret, fit_stats_.holdout_loss, decision_.k,
                  settings_.steps_per_epoch / std::max(secs, 1e-9),
                  Duration(secs * (settings_.epochs - epoch_)).c_str());
    *status << buf << std::endl;
  }
}

void Trainer::EnvStep() {
  const long start_updates = std::max<long>(settings_.random_steps, settings_.batch_size);
  // Algorithm 2, line 3, refit every model_train_every steps as MBPO does.
  if ((model_ || l2a_) && samples() >= start_updates &&
      (!model_fitted_ || since_fit_ >= settings_.model_train_every)) {
    FitModel();
    since_fit_ = 0;
    since_rollout_ = settings_.rollout_every;  // Fresh rollouts from the refitted model.
  }
  // Line 5: act with pi_phi (uniformly at random for the first random_steps).
  auto t0 = std::chrono::steady_clock::now();
  if (!episode_open_) StartEpisode();
  const int e = d_env_.NumEpisodes() - 1, t = d_env_.EpisodeLength(e);
  const envs::EnvSpec& spec = env_->Spec();
  if (samples() < settings_.random_steps) {
    for (int d = 0; d < layout_.act_dim; ++d) {
      std::uniform_real_distribution<double> u(spec.action_low(d), spec.action_high(d));
      env_action_(d) = u(rng_);
    }
    if (estimator_) estimator_->RecordUniform();
  } else if (l2a_) {
    d_env_.FillWindow(e, t, act_window_, 0);
    l2a_->Act(act_window_, 0, d_env_.Observation(e, t), &nominal_, rng_, &plan_action_);
    env_action_ = plan_action_.cast<double>();
  } else {
    d_env_.FillWindow(e, t, act_window_, 0);
    act_obs_.row(0) = d_env_.Observation(e, t).transpose();
    sac_->Act(act_window_, act_obs_, /*deterministic=*/false, rng_, &act_action_);
    env_action_ = act_action_.row(0).transpose().cast<double>();
    if (estimator_) estimator_->RecordActing(*sac_, act_window_, act_obs_);
  }
  if (model_) model_->BeforeEnvStep(*env_, env_action_);
  const envs::StepResult& r = env_->Step(env_action_);
  d_env_.Append(env_action_.cast<float>(), static_cast<float>(r.reward), r.obs.cast<float>(), r.terminated);
  if (r.terminated || r.truncated) episode_open_ = false;
  ++since_fit_;
  ++since_rollout_;
  times_.env += Seconds(t0);

  // Lines 6-9: M rollouts per step, run for rollout_every steps at once.
  if (model_ && model_fitted_ && decision_.model_weight > 0 && since_rollout_ >= settings_.rollout_every) {
    t0 = std::chrono::steady_clock::now();
    Rollouts(static_cast<int>(since_rollout_));
    since_rollout_ = 0;
    times_.rollouts += Seconds(t0);
  }
  // Lines 10-12: G policy updates.
  if (!l2a_ && samples() >= start_updates) {
    t0 = std::chrono::steady_clock::now();
    PolicyUpdates(settings_.policy_updates_per_step);
    times_.policy += Seconds(t0);
  }
  // The live estimates at the end of the epoch, before its evaluation row.
  if (estimator_ && samples() % settings_.steps_per_epoch == 0) {
    t0 = std::chrono::steady_clock::now();
    ExtendEpsMSplit();
    estimator_->Measure({d_env_, *sac_, model_.get(), model_fitted_, since_fit_, holdout_steps_,
                         schedule_.depth_aware() ? schedule_.MaxK() : 0, [this](const std::string& w) { Event(w); }});
    if (study_log_) study_log_->Append(samples(), epoch_, estimator_->study());
    times_.estimates += Seconds(t0);
  }
  if (samples() % settings_.eval_every == 0) {
    t0 = std::chrono::steady_clock::now();
    Evaluate();
    times_.evaluation += Seconds(t0);
  }
}

void Trainer::ExtendEpsMSplit() {
  // D_env only grows and a step's side never changes, so only new steps are classified.
  for (long i = static_cast<long>(fit_steps_.size() + holdout_steps_.size()); i < d_env_.NumSteps(); ++i)
    (IsEpsMHoldout(i, settings_.eps_m_holdout) ? holdout_steps_ : fit_steps_).push_back(i);
}

void Trainer::FitModel() {
  const auto t0 = std::chrono::steady_clock::now();
  ExtendEpsMSplit();
  // l2a: GrBAL's meta-training on all of D_env (it restores its own parameters on a non-finite step).
  const ModelFitStats stats = l2a_ ? l2a_->model().MetaTrain(d_env_, rng_) : model_->Fit(d_env_, fit_steps_, rng_);
  if (!stats.finite) {
    if (model_) model_->DecodeState(last_good_model_, "last good model");
    guard_.Failed("model fit produced non-finite losses or parameters; restored the last good model", epoch_);
  } else {
    guard_.Succeeded();
    fit_stats_ = stats;
    model_fitted_ = true;
    if (model_) last_good_model_ = model_->EncodeState();
  }
  times_.model += Seconds(t0);
}

KDecision Trainer::Decide() const {
  return schedule_.Decide(epoch_, estimates(), settings_.gamma, decision_.k,
                          estimator_ ? &estimator_->previous() : nullptr);
}

void Trainer::Rollouts(int count_steps) {
  const long branches = static_cast<long>(settings_.rollouts_per_step) * count_steps;
  rollout_->Run(d_env_, *sac_, *model_, branches, decision_.k, rng_, &d_model_);
}

void Trainer::PolicyUpdates(int count) {
  const int n = settings_.batch_size;
  const int n_model = model_ ? BatchMixer::ModelRows(n, settings_.real_ratio, decision_.model_weight,
                                                     d_model_.NumSteps() == 0)
                             : 0;
  for (int g = 0; g < count; ++g) {
    mixer_.Fill(d_env_, d_model_, n - n_model, n_model, sac_->threads(), rng_, batch_);
    if (hooks_.before_policy_update) hooks_.before_policy_update(samples(), g, batch_);
    const SacStats st = sac_->Update(batch_, rng_);
    if (!st.finite) {
      guard_.Failed("policy update had non-finite losses or gradients; skipped", epoch_);
    } else if (!st.parameters_finite) {
      sac_->DecodeState(last_good_sac_, "last good policy");
      guard_.Failed("policy parameters became non-finite; restored the state of the last checkpoint", epoch_);
    } else {
      guard_.Succeeded();
      q_loss_sum_ += st.critic_loss;
      policy_loss_sum_ += st.actor_loss;
      alpha_ = st.alpha;
      ++loss_count_;
    }
  }
}

void Trainer::Evaluate() {
  const long index = samples() / settings_.eval_every;
  const std::uint64_t seed = common::DeriveSeed(settings_.seed, 2000000 + index);
  const EvaluationResult res = l2a_ ? evaluator_->Run(
                                          [this](const HistoryWindows& w, const Eigen::MatrixXf& obs,
                                                 const std::vector<bool>& live, std::mt19937_64& rng,
                                                 Eigen::MatrixXf* actions) {
                                            for (int i = 0; i < w.rows(); ++i) {
                                              if (!live[i]) continue;
                                              if (w.length(i) == 0) l2a_->ResetNominal(&eval_nominals_[i]);
                                              l2a_->Act(w, i, obs.row(i).transpose(), &eval_nominals_[i], rng,
                                                        &plan_action_);
                                              actions->row(i) = plan_action_.transpose();
                                            }
                                          },
                                          seed)
                                    : evaluator_->Run(*sac_, seed);
  ProgressRow row;
  row.samples = samples();
  row.epoch = epoch_;
  row.return_mean = res.return_mean;
  row.return_std = res.return_std;
  row.k = decision_.k;
  row.k_reason = decision_.reason;
  row.bound = decision_.discrepancy;
  row.vacuous = std::isnan(decision_.discrepancy) ? kNotMeasured : decision_.vacuous;
  row.seed = settings_.seed;
  row.algo = settings_.algo;
  row.env = settings_.env;
  row.wall_time = wall_offset_ + Seconds(session_start_);
  row.model_train_loss = fit_stats_.train_loss;
  row.model_holdout_loss = fit_stats_.holdout_loss;
  if (loss_count_ > 0) {
    row.q_loss = q_loss_sum_ / loss_count_;
    row.policy_loss = policy_loss_sum_ / loss_count_;
  }
  row.alpha = alpha_;
  row.model_weight = model_ ? decision_.model_weight : kNotMeasured;
  row.model_samples = d_model_.NumSteps();
  row.nan_events = guard_.total();
  row.estimates = estimates();
  log_.Append(row);
  last_return_ = res.return_mean;
  q_loss_sum_ = policy_loss_sum_ = 0;
  loss_count_ = 0;
}

}  // namespace m3po::agent
