// Measures the live estimates (agent/estimates.h) of a run from its own data:
// eps_pi against the policies that collected D_env (agent/data/collection_record.h),
// or against pi_D fitted by behaviour cloning of D_env (Figure 12), the
// model's errors eps_m and eps_m' and its per-depth errors E_j, eps_r, r_max
// and the slope over the last epochs (docs/trainer.md, "Estimates").
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "agent/data/collection_record.h"
#include "common/byte_io.h"
#include "agent/data/episode_store.h"
#include "agent/depth_probe.h"
#include "agent/estimate_study.h"
#include "agent/estimates.h"
#include "agent/model/rollout_model.h"
#include "agent/policy/behaviour_cloning.h"
#include "agent/policy/sac.h"
#include "agent/trainer_settings.h"
#include "estimators/model_error.h"
#include "estimators/policy_shift.h"
#include "estimators/reward_error.h"
#include "estimators/slope.h"

namespace m3po::agent {

// How the estimates are measured; fixed settings, not on the command line.
struct EstimateSettings {
  // pi_D of eps_pi (TrainerSettings::eps_pi_reference): each sampled step's own
  // collecting policy, or one Gaussian behaviour-cloned on all of D_env.
  enum class PiD { kCollectors, kBehaviourCloning };
  PiD pi_d = PiD::kCollectors;
  int bc_steps = 200;           // Behaviour-cloning updates of pi_D per epoch (warm-started, kBehaviourCloning), >= 1.
  int bc_batch_size = 256;      // D_env rows per pi_D update, >= 1.
  int policy_histories = 512;   // D_env windows sampled for eps_pi, >= 2.
  int model_rows = 512;         // D_env rows sampled for eps_m; most recent fresh rows kept for eps_m', >= 2.
  int min_fresh_rows = 10;      // eps_m' is nan with fewer untrained-on rows, >= 2.
  estimators::PolicyShiftSettings policy_shift;  // quantile 0.95, 128 MC draws.
  estimators::ModelErrorSettings model_error;    // resolution 0.1, 64 MC draws.
  estimators::RewardErrorSettings reward_error;
  estimators::RMaxSettings r_max;                // 10% relative margin.
  estimators::SlopeWindowSettings slope;         // last 20 epochs, OLS.
  DepthProbeSettings depth;                      // 128 starts, depths 1..10 (more if the schedule needs).
  void Validate() const;
};

// What one measurement reads from the run.
struct EstimateInputs {
  const EpisodeStore& d_env;
  Sac& policy;                      // pi_phi.
  RolloutModel* model;              // Null, or a model whose dynamics() may be null (the oracle).
  bool model_fitted;
  long since_fit;                   // D_env's newest steps not yet fitted on: eps_m''s fresh data.
  const std::vector<long>& holdout; // D_env steps no fit uses: eps_m's data.
  int depth_k_max;                  // E_j are measured for j = 1..max(this, settings' depth).
  std::function<void(const std::string&)> event;  // Told what could not be measured and why.
};

// pi_phi's and the collectors' pre-tanh heads at D_env's steps `steps`
// (insertion order; the collection record holds one entry per D_env step),
// through scratch. False if any is non-finite.
bool CollectorHeadsAt(const EpisodeStore& d_env, const CollectionRecord& collection, const std::vector<long>& steps,
                      Sac& policy, TransitionBatch& scratch, PolicyHeads* heads);

// Measures Estimates for one run, from its own generator (so measuring never
// changes training), keeping pi_D (fitted by behaviour cloning, Figure 12)
// and the slope's window of (eps_pi, eps_m') points between epochs.
class LiveEstimator {
 public:
  // env: the action bounds and, with eps_resolution `auto`, the model errors'
  // resolution; policy: pi_phi's architecture, which pi_D shares; the run's
  // settings give pi_D's learning rate and the model errors' resolution;
  // pi_d_seed: pi_D's initial parameters; seed: the estimators' own generator;
  // study_seed: the estimator study's (TrainerSettings::eps_study), one per measurement.
  LiveEstimator(const WindowLayout& layout, const envs::EnvSpec& env, const MetaPolicySettings& policy,
                const TrainerSettings& settings, std::uint64_t pi_d_seed, std::uint64_t seed,
                std::uint64_t study_seed);

  // The policy that collects D_env's next step: the uniform random one, or
  // pi_phi acting on (window, obs) (one row each), whose pre-tanh Gaussian
  // there is recorded (GaussianParams draws nothing, so training is unchanged).
  void RecordUniform() { collection_.AppendUniform(); }
  void RecordActing(Sac& policy, const HistoryWindows& window, const Eigen::MatrixXf& obs);

  // Updates pi_D (behaviour cloning only), then measures every estimate it
  // can (docs/trainer.md, "Estimates"); returns the new record (also
  // latest()). The collection record must hold one entry per D_env step.
  const Estimates& Measure(const EstimateInputs& in);
  const Estimates& latest() const { return latest_; }
  // The record before latest() (all nan before the second measurement): what
  // the bound schedule compares the latest estimates with.
  const Estimates& previous() const { return previous_; }
  // The latest measurement's study rows (agent/estimate_study.h): empty
  // without eps_study or when the model was not measured.
  const std::vector<StudyRow>& study() const { return study_; }
  const CollectionRecord& collection() const { return collection_; }
  const EstimateSettings& settings() const { return est_settings_; }

  // pi_D, the generator, the latest and previous records, the slope's points
  // and the collection record.
  void Save(common::ByteWriter& w);
  void Load(common::ByteReader& r);

 private:
  TrainerSettings settings_;
  envs::ModelErrorResolution resolution_;  // settings_.eps_resolution with `auto` resolved.
  EstimateSettings est_settings_;
  WindowLayout layout_;
  std::mt19937_64 rng_;
  BehaviourCloning pi_d_;
  bool pi_d_fitted_ = false;
  estimators::SlopeWindow slope_window_;
  // (eps_pi, eps_m', eps_m' std error, eps_pi std error) fed to slope_window_.
  std::vector<double> slope_points_;
  Estimates latest_, previous_;
  CollectionRecord collection_;
  TransitionBatch batch_;
  Eigen::MatrixXf act_mean_, act_log_std_;  // RecordActing's one row.
  std::vector<double> study_resolutions_;
  std::uint64_t study_seed_;
  std::vector<StudyRow> study_;
};

}  // namespace m3po::agent
