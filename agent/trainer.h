// Algorithm 2 (M3PO) and its baselines in one loop (agent/algorithm.h):
//   m3po   meta-model (GRU ensemble) + branched meta-rollouts + SAC on D_mix;
//   m2po   the same with the non-adaptive MLP ensemble (A.13);
//   pearl  no model: SAC with the context encoder on D_env only;
//   sac    no model, no context encoder: SAC's pi(a | o) on D_env;
//   mbpo   m2po's MLP ensemble and rollouts with sac's policy (MBPO);
//   l2a    no SAC: MPPI on a MAML dynamics model adapted to the last M steps (GrBAL).
// One run lives in one directory: config.ini (resolved settings, written at
// start), progress.csv (docs/logs.md), checkpoint.bin (every epoch, atomic)
// events.log (non-finite updates and restores) and run.lock (held while a
// trainer runs there: one per directory). docs/trainer.md has the
// loop as implemented and every deviation from the paper.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "agent/batch_mixer.h"
#include "agent/data/branch_store.h"
#include "agent/branched_rollout.h"
#include "agent/depth_probe.h"
#include "agent/data/episode_store.h"
#include "agent/k_schedule.h"
#include "agent/l2a_controller.h"
#include "agent/live_estimator.h"
#include "agent/model/rollout_model.h"
#include "agent/policy_evaluation.h"
#include "agent/progress_log.h"
#include "agent/policy/sac.h"
#include "agent/trainer_settings.h"
#include "agent/update_guard.h"
#include "common/byte_io.h"
#include "common/file_lock.h"
#include "envs/env.h"

namespace m3po::agent {

// Wall-clock seconds of the parts of an epoch (for the status line and the benchmark).
struct EpochTimes {
  double env = 0;        // Acting with pi_phi and stepping the environment.
  double model = 0;      // Model fits (line 3).
  double rollouts = 0;   // Branched rollouts (lines 6-9).
  double policy = 0;     // Policy updates (lines 10-12).
  double evaluation = 0; // Evaluation episodes and progress.csv.
  double estimates = 0;  // pi_D fit and the estimators (end of the epoch).
  double checkpoint = 0;
};

// Whether D_env's step `step` (insertion order) is one of the eps_m rows no
// model fit uses: a fixed hash of the index below `share`, so the split needs
// no generator, never changes as D_env grows, and survives resumes.
bool IsEpsMHoldout(long step, double share);

// Extension points for instrumentation and fault-injection tests; none by
// default. Not saved in checkpoints: set them again after Resume.
struct TrainerHooks {
  // Called with the sample count and the update's index within its step
  // (0..G-1) on every policy batch just before its SAC update; may modify it.
  std::function<void(long samples, int update, TransitionBatch& batch)> before_policy_update;
};

class Trainer {
 public:
  // A new run in out_dir (created if missing). Refuses a directory that
  // CheckFreshRunDirectory refuses. Writes out_dir/config.ini.
  Trainer(const TrainerSettings& settings, const std::string& out_dir);
  // Continues the run in dir from dir/checkpoint.bin, with its settings, on
  // `threads` threads if given (results do not depend on it; later
  // checkpoints record it, config.ini keeps the run's first value).
  static std::unique_ptr<Trainer> Resume(const std::string& dir, std::optional<int> threads = std::nullopt);
  ~Trainer();

  // Runs epochs until settings().epochs are done, or at most max_epochs more
  // if >= 0 (for tests). status: one line per epoch, or null. Throws
  // std::runtime_error when non-finite updates repeat max_nan_failures
  // times in a row (the checkpoints of earlier epochs stay).
  void Run(std::ostream* status, int max_epochs = -1);
  void set_hooks(TrainerHooks hooks) { hooks_ = std::move(hooks); }

  const TrainerSettings& settings() const { return settings_; }
  const ProgressLog& log() const { return log_; }
  int epoch() const { return epoch_; }
  long samples() const { return d_env_.NumSteps(); }
  const EpisodeStore& d_env() const { return d_env_; }
  const BranchStore& d_model() const { return d_model_; }
  const EpochTimes& last_epoch_times() const { return times_; }
  // The latest estimates (all nan for the algorithms without a model).
  const Estimates& estimates() const { return estimator_ ? estimator_->latest() : no_estimates_; }
  // The estimator (its collection record included); null for the algorithms without a model.
  const LiveEstimator* estimator() const { return estimator_.get(); }
  Sac& sac() { return *sac_; }
  std::string CheckpointPath() const { return dir_ + "/checkpoint.bin"; }

 private:
  Trainer(const TrainerSettings& settings, const std::string& out_dir, bool resuming);
  void RunEpoch(std::ostream* status);
  void EnvStep();
  void StartEpisode();
  void ExtendEpsMSplit();
  void FitModel();
  void Rollouts(int count_steps);
  void PolicyUpdates(int count);
  void Evaluate();
  KDecision Decide() const;
  void SaveCheckpoint();
  void LoadCheckpoint();
  void CheckCounters(const common::ByteReader& r) const;  // Throws r's FormatError naming the counter.
  template <typename Archive>
  void VisitState(Archive& a);
  void Event(const std::string& what);
  bool UsesModel() const;
  bool UsesHistory() const;  // A context encoder or the meta-model reads windows.

  TrainerSettings settings_;
  std::string dir_;
  std::string unguarded_;                   // Why lock_ could not be taken, or "".
  std::unique_ptr<common::FileLock> lock_;  // dir_/run.lock: the only trainer in dir_ (LockRunDirectory).
  KSchedule schedule_;
  std::unique_ptr<envs::Env> env_;
  WindowLayout layout_;
  EpisodeStore d_env_;
  BranchStore d_model_;
  std::unique_ptr<Sac> sac_;
  std::unique_ptr<RolloutModel> model_;  // Null for the algos without a model.
  std::unique_ptr<BranchedRollout> rollout_;
  std::unique_ptr<PolicyEvaluator> evaluator_;
  ProgressLog log_;
  std::mt19937_64 rng_;           // The training stream: actions, samples, rollouts, updates.
  std::unique_ptr<LiveEstimator> estimator_;  // Null for the algorithms without a model.
  std::unique_ptr<StudyLog> study_log_;       // DIR/estimates-study.csv; null without eps_study.
  std::unique_ptr<L2aController> l2a_;        // Acts instead of sac_ for l2a; null otherwise.
  Estimates no_estimates_;

  // Loop state (all checkpointed).
  int epoch_ = 0;
  KDecision decision_;
  long episodes_started_ = 0;
  bool episode_open_ = false;
  long since_fit_ = 0, since_rollout_ = 0;
  bool model_fitted_ = false;
  ModelFitStats fit_stats_;
  double q_loss_sum_ = 0, policy_loss_sum_ = 0, alpha_ = kNotMeasured;
  long loss_count_ = 0;
  UpdateGuard guard_;  // Non-finite fits and updates: counted, logged, stopped after max_nan_failures.
  double last_return_ = kNotMeasured;
  double wall_offset_ = 0;  // Seconds of earlier sessions of this run.
  Eigen::MatrixXf nominal_;  // l2a: the MPPI plan of the current episode.
  std::string last_good_sac_, last_good_model_;
  // D_env steps the model fits on / eps_m is measured on: derived from D_env (rebuilt after a
  // resume), extended to its new steps by ExtendEpsMSplit before each use.
  std::vector<long> fit_steps_, holdout_steps_;

  // Scratch.
  std::chrono::steady_clock::time_point session_start_;
  EpochTimes times_;
  HistoryWindows act_window_;
  Eigen::MatrixXf act_obs_, act_action_;
  Eigen::VectorXd env_action_;
  Eigen::VectorXf plan_action_;
  std::vector<Eigen::MatrixXf> eval_nominals_;  // l2a: one MPPI plan per evaluation episode.
  TransitionBatch batch_;
  BatchMixer mixer_;
  TrainerHooks hooks_;
};

}  // namespace m3po::agent
