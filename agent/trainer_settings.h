// Every hyperparameter of a training run (Algorithm 2), with its default and
// why, settable from an INI config file and from `m3po train` flags under the
// same names. docs/trainer.md explains the choices.
#pragma once

#include <string>
#include <vector>

#include "agent/l2a_controller.h"
#include "agent/model/dynamics_ensemble.h"
#include "agent/model/meta_model.h"
#include "agent/result_neutral_settings.h"
#include "agent/policy/sac.h"
#include "envs/env.h"

namespace m3po::agent {

// Upper bounds on the sizes a user gives the trainer, checked by Validate
// before anything is allocated. Each is far above what the paper or MBPO use
// and below what exhausts this machine (2 cores, 23 GB; docs/reliability.md).
struct TrainerLimits {
  // Environment steps of a run (epochs x steps_per_epoch, computed without
  // overflow): ten times the paper's longest runs; D_env then holds about
  // 1.2 GB of halfcheetah steps and its checkpoint stays under ReadFile's 4 GB.
  static constexpr long kMaxSamples = 10000000;
  // One hidden layer's width: a 4096 x 4096 float layer is 64 MB, 256 MB with
  // its gradient and Adam's two moments.
  static constexpr long kMaxWidth = 4096;
  static constexpr long kMaxLayers = 16;
  // Hidden-to-hidden weights of one network (sum of w_i * w_{i+1}): one
  // 4096 x 4096 layer; five SAC networks then need at most about 1.3 GB.
  static constexpr long kMaxNetworkWeights = 4096L * 4096L;
  // A GRU holds 3 (in + h) h weights: 1024 keeps it under 25 MB.
  static constexpr long kMaxRecurrentWidth = 1024;
  static constexpr long kMaxLatent = 1024;                 // z; the paper's is 5.
  static constexpr long kMaxEnsemble = 100;                // B; MBPO uses 7.
  static constexpr long kMaxEvalEpisodes = 1000;           // ~17 min of halfcheetah per evaluation.
  static constexpr long kMaxHistory = 1000;                // H; a batch of windows is batch x H x (o, a, r).
  // Rows of one gradient step: 16384 x 4096 floats is 256 MB per cached activation.
  static constexpr long kMaxBatch = 16384;
  static constexpr long kMaxRolloutsPerStep = 10000;       // M; Table 1 uses at most 1000.
  static constexpr long kMaxUpdatesPerStep = 1000;         // G; MBPO uses 20-40.
  static constexpr long kMaxModelBuffer = 20000000;        // D_model steps: about 2 GB at ~100 B a step.
  static constexpr long kMaxPasses = 100000;               // Model (and l2a) epochs per refit.
  static constexpr long kMaxThreads = agent::kMaxThreads;
  static constexpr long kMaxNanFailures = 1000000;
};

// A double setting's automatic value, written `auto`; Validate allows it where it means something.
inline constexpr double kAutoSetting = kAutoTargetEntropy;

struct TrainerSettings {
  // Run.
  std::string env = "point-mass";       // envs::MakeEnv name.
  std::string algo = "m3po";            // agent/algorithm.h: m3po | m2po | pearl-rnn | pearl-vanilla | sac | mbpo | l2a.
  std::string k_schedule = "fixed:1";   // KSchedule spec; Table 1 uses k = 1 for most envs.
  unsigned long seed = 0;               // The one base seed; every generator derives from it.
  int threads = 0;                      // OpenMP threads of the model fit and the policy update (0: all cores); results do not depend on it.

  // Algorithm 2 loop (Table 1 / MBPO).
  int epochs = 100;                     // N.
  int steps_per_epoch = 1000;           // E (Table 1).
  int rollouts_per_step = 400;          // M: branched rollouts per env step (MBPO 400; Table 1 500-1000).
  int rollout_every = 250;              // Rollouts run in batches of M * rollout_every every this many steps (MBPO).
  int model_train_every = 250;          // Model refit every this many env steps (MBPO; Algorithm 2 line 3 is once per epoch).
  int policy_updates_per_step = 20;     // G (MBPO's default).
  int random_steps = 5000;              // Uniform-random exploration steps before pi_phi acts (MBPO).
  double real_ratio = 0.05;             // Share of D_env in policy batches (MBPO); D_model has the rest.
  int model_retain_epochs = 1;          // D_model capacity = this * E * M * max k (MBPO keeps 1 epoch) ...
  long model_buffer_cap = 2000000;      // ... but at most this many steps (memory: ~100 B per step).
  int history_length = 16;              // H: steps of history kept in every window (approximates h_t).

  // Evaluation (Figure 1).
  int eval_every = 1000;                // Training samples between evaluations.
  int eval_episodes = 50;               // Fresh episodes per evaluation (fixed meta-policy, random tasks).

  // Meta-policy: SAC (MBPO / PEARL defaults; each lives in SacSettings).
  double gamma = SacSettings().discount;
  int batch_size = SacSettings().batch_size;
  double policy_lr = SacSettings().actor_lr;  // Actor, critics, temperature and encoder.
  std::vector<int> policy_hidden = SacSettings().critic_hidden;
  double tau = SacSettings().tau;       // Polyak averaging of the target critics.
  double target_entropy = kAutoTargetEntropy;  // `auto`: -|A| (the SAC default).
  int latent_size = 5;                  // z (PEARL-style context encoder).
  double kl_weight = SacSettings().kl_weight;  // KL(q(z|h) || N(0, I)) weight.
  int encoder_hidden = 32;              // Context encoder's GRU width (docs/trainer.md: why 32).
  std::vector<int> encoder_product_hidden = {200, 200, 200};  // pearl-vanilla's per-transition MLP (oyster).

  // Meta-model p_theta (section 6) / M2PO's MLP ensemble (agent/model/dynamics_ensemble.h).
  std::string model = "learned";        // learned: the algo's model; oracle: the true dynamics (agent/model/oracle_model.h).
  // The defaults of both models live in DynamicsEnsembleSettings (agent/model/dynamics_ensemble.h).
  int ensemble_size = DynamicsEnsembleSettings().ensemble_size;  // B (MBPO 7).
  int elites = DynamicsEnsembleSettings().num_elites;  // Members used in rollouts (MBPO 5 of 7).
  std::vector<int> model_hidden = {};   // Empty: the model's own default (m3po 2 x 400 as section 6; m2po 4 x 200).
  int model_gru_hidden = DefaultMetaModelSettings().gru_hidden;  // "five sigmoid units" (section 6); m3po only.
  int model_history_rewards = 1;        // 1: the GRU also reads r_i (the paper's h_t has none, but in the
                                        // fwd/bwd tasks only rewards reveal the task); 0: (o_i, a_i) only.
  double model_lr = DynamicsEnsembleSettings().learning_rate;  // Adam (MBPO).
  int model_batch_size = DynamicsEnsembleSettings().batch_size;
  double model_weight_decay = DynamicsEnsembleSettings().weight_decay;  // Decoupled (AdamW), on weights.
  double model_holdout = DynamicsEnsembleSettings().holdout_fraction;  // Held-out share for early termination (MBPO: 0.2).
  int model_max_epochs = DynamicsEnsembleSettings().max_epochs;  // Cap on passes per refit (early termination usually stops sooner).
  int model_fit_rows = 100000;          // A refit uses D_env (less the eps_m hold-out) up to this many rows, else a sample.
  double eps_m_holdout = 0.1;           // Share of D_env no model fit ever uses: eps_m is measured on it
                                        // (chosen by a hash of each step's index; 0: eps_m not measured).
  double eps_resolution = kAutoSetting; // s of the smoothed TV (estimators/model_error.h) for eps_m, eps_m',
                                        // E_j ... `auto`: the env's (EnvSpec::model_error_resolution and its units) ...
  int eps_resolution_per_std = 0;       // ... in target units (0), or s times each output's std over D_env (1):
                                        // with many outputs of different scales (MuJoCo) a fixed s saturates TV at 1.
  std::string eps_aggregation = "joint"; // Model errors over the outputs: joint (Monte Carlo TV of the joint law)
                                        // or per-dim (the closed-form upper bound from per-dimension terms).
  std::string eps_study;                // Resolutions re-measured beside the run's own, e.g. 0.03,0.1,0.3,1: each in
                                        // target units and per output std, both aggregations, into
                                        // DIR/estimates-study.csv (docs/estimators.md); empty: no study.
  double eps_pi_resolution = 0.0;       // s of eps_pi's TV, pre-tanh action units: both policies' actions jittered by
                                        // N(0, s^2) before tanh (estimators/policy_shift.h); 0: unsmoothed (Definition 2).
  double eps_pi_cell = 0.0;             // Width of eps_pi's action cells, action units: both policies read by the cell
                                        // of [-1, 1]^|A| their action falls in (estimators/action_cells.h); 0: off.
                                        // At most one of eps_pi_resolution and eps_pi_cell is non-zero.
  std::string eps_pi_reference = "collectors";  // pi_D for eps_pi: the policies that collected each D_env step
                                        // (exact), or bc: one behaviour-cloned Gaussian on all of D_env (Figure 12).

  // L2A (--algo l2a): its model, meta-training and planner (agent/l2a_controller.h); the loop's
  // random-steps and model-train-every apply, the SAC and model settings above do not.
  L2aSettings l2a;

  // Safety.
  int max_nan_failures = 5;             // Consecutive non-finite updates tolerated before the run stops.

  // Throws std::invalid_argument naming the parameter and its range
  // (TrainerLimits for the sizes), before anything is allocated.
  void Validate() const;
};

// Visits every setting as (name, field reference, help). Names are the INI
// keys and the `--name` flags. Fields are std::string, unsigned long, long,
// int, double (in shortest round-trip form; NaN, the automatic value, as
// `auto`) or std::vector<int> (written comma-separated; empty as `default`).
template <typename Visitor>
void VisitSettings(TrainerSettings& s, Visitor&& v) {
  v("env", s.env, "environment name (m3po env list)");
  v("algo", s.algo, "m3po | m2po | pearl-rnn | pearl-vanilla | sac | mbpo | l2a (docs/trainer.md; pearl = pearl-rnn)");
  v("k-schedule", s.k_schedule, "fixed:K | linear:x,y,a,b | m3po-h:a,b | bound[:theorem=3|7|depth,form=tight,kmax=N,every=E]");
  v("seed", s.seed, "base seed of every generator");
  v("threads", s.threads, "OpenMP threads of the model fit and the policy update, 0 = all cores (results do not depend on it)");
  v("epochs", s.epochs, "N: training epochs");
  v("steps-per-epoch", s.steps_per_epoch, "E: environment steps per epoch");
  v("rollouts-per-step", s.rollouts_per_step, "M: branched meta-rollouts per environment step");
  v("rollout-every", s.rollout_every, "run the rollouts of this many steps as one batch");
  v("model-train-every", s.model_train_every, "refit the model every this many environment steps");
  v("policy-updates-per-step", s.policy_updates_per_step, "G: policy gradient updates per environment step");
  v("random-steps", s.random_steps, "uniform-random exploration steps at the start");
  v("real-ratio", s.real_ratio, "share of D_env samples in policy batches, in [0, 1]");
  v("model-retain-epochs", s.model_retain_epochs, "epochs of rollouts D_model keeps");
  v("model-buffer-cap", s.model_buffer_cap, "upper bound on the D_model capacity in steps");
  v("history-length", s.history_length, "H: history steps in every window");
  v("eval-every", s.eval_every, "training samples between evaluations");
  v("eval-episodes", s.eval_episodes, "evaluation episodes per evaluation");
  v("gamma", s.gamma, "discount in [0, 1)");
  v("batch-size", s.batch_size, "policy batch size");
  v("policy-lr", s.policy_lr, "learning rate of actor, critics, temperature and encoder");
  v("policy-hidden", s.policy_hidden, "hidden widths of actor and critics, e.g. 256,256");
  v("tau", s.tau, "Polyak coefficient of the target critics, in (0, 1]");
  v("target-entropy", s.target_entropy, "SAC target entropy, or auto (-|A|)");
  v("latent-size", s.latent_size, "size of the latent context z");
  v("kl-weight", s.kl_weight, "weight of the encoder's KL to N(0, I)");
  v("encoder-hidden", s.encoder_hidden, "GRU width of the recurrent context encoder (m3po, m2po, pearl-rnn)");
  v("encoder-product-hidden", s.encoder_product_hidden,
    "hidden widths of pearl-vanilla's per-transition encoder MLP, e.g. 200,200,200");
  v("model", s.model, "learned (the algo's model) | oracle (rollouts stepped by the real env) | oracle-reward, oracle-dynamics (true rewards or true next observations with the learned rest, k = 1); oracles are diagnostics");
  v("ensemble-size", s.ensemble_size, "B: model ensemble members");
  v("elites", s.elites, "members used in rollouts (best on held-out data)");
  v("model-hidden", s.model_hidden, "hidden widths of each member's feed-forward net, e.g. 400,400 (default: the model's)");
  v("model-gru-hidden", s.model_gru_hidden, "GRU width of the meta-model");
  v("model-history-rewards", s.model_history_rewards, "1: the meta-model's GRU reads rewards too, 0: (o, a) only");
  v("model-lr", s.model_lr, "model learning rate");
  v("model-batch-size", s.model_batch_size, "model batch size");
  v("model-weight-decay", s.model_weight_decay, "model weight decay");
  v("model-holdout", s.model_holdout, "held-out share of D_env for early termination, in [0, 0.5]");
  v("model-max-epochs", s.model_max_epochs, "cap on passes over D_env per model refit");
  v("model-fit-rows", s.model_fit_rows, "rows of D_env a model refit uses at most");
  v("eps-m-holdout", s.eps_m_holdout, "share of D_env the model never fits on, where eps_m is measured, in [0, 0.5]");
  v("eps-resolution", s.eps_resolution,
    "resolution s of the smoothed-TV model errors (eps_m, eps_m', E_j), > 0, or auto: the environment's s and "
    "units (m3po env info: 0.1 target units on point-mass, 1 output std on the MuJoCo tasks)");
  v("eps-resolution-per-std", s.eps_resolution_per_std,
    "with a numeric eps-resolution, 0: s in target units; 1: s times each output's standard deviation over D_env");
  v("eps-aggregation", s.eps_aggregation,
    "model errors over the outputs: joint (Monte Carlo TV) | per-dim (closed-form upper bound from per-dimension TVs)");
  v("eps-study", s.eps_study,
    "resolutions re-measured each epoch into DIR/estimates-study.csv, e.g. 0.03,0.1,0.3,1 (units and per std, "
    "joint and per-dim; training unchanged); empty: none");
  v("eps-pi-resolution", s.eps_pi_resolution,
    "resolution s of eps_pi's TV in pre-tanh action units (both policies jittered by N(0, s^2) before tanh), "
    "in [0, 10]; 0: unsmoothed (Definition 2)");
  v("eps-pi-cell", s.eps_pi_cell,
    "width of eps_pi's action cells in action units (both policies read by the cell, of ceil(2 / width) per "
    "dimension on [-1, 1], their action falls in), in [0, 2]; 0: off; not with eps-pi-resolution");
  v("eps-pi-reference", s.eps_pi_reference,
    "pi_D of eps_pi: collectors (the policy that collected each D_env step) | bc (behaviour cloning, Figure 12)");
  v("l2a-hidden", s.l2a.model.hidden, "l2a: hidden widths of the MAML dynamics model, e.g. 128,128");
  v("l2a-activation", s.l2a.model.activation, "l2a: relu | tanh");
  v("l2a-inner-lr", s.l2a.model.inner_lr, "l2a: alpha, the inner (adaptation) step's learning rate");
  v("l2a-lr", s.l2a.model.lr, "l2a: Adam learning rate of the meta-objective");
  v("l2a-meta-batch-size", s.l2a.model.meta_batch_size, "l2a: trajectory segments per meta-gradient step");
  v("l2a-past", s.l2a.model.past, "l2a: M, past transitions the model adapts on");
  v("l2a-future", s.l2a.model.future, "l2a: K, following transitions of the meta-training loss");
  v("l2a-max-epochs", s.l2a.model.max_epochs, "l2a: cap on meta-training epochs per refit (early stopping usually stops sooner)");
  v("l2a-valid-split", s.l2a.model.valid_split, "l2a: share of episodes held out for early stopping, in [0, 1)");
  v("l2a-persistence", s.l2a.model.persistence, "l2a: persistence of the validation loss's rolling average, in [0, 1)");
  v("l2a-first-order", s.l2a.model.first_order, "l2a: 1 first-order MAML, 0 second order (through the inner step)");
  v("l2a-mppi-samples", s.l2a.mppi.samples, "l2a: N, MPPI action sequences per step");
  v("l2a-mppi-horizon", s.l2a.mppi.horizon, "l2a: H, MPPI planning horizon in steps");
  v("l2a-mppi-temperature", s.l2a.mppi.temperature, "l2a: MPPI lambda, in units of the sampled returns' std, > 0");
  v("l2a-mppi-noise", s.l2a.mppi.noise, "l2a: MPPI perturbation std as a share of half the action range");
  v("l2a-mppi-discount", s.l2a.mppi.discount, "l2a: discount of the planned return, in (0, 1]");
  v("max-nan-failures", s.max_nan_failures, "consecutive non-finite updates before the run stops");
}

// TrainerLimits in one paragraph for `m3po train --help`.
std::string DescribeLimits();

// The settings as INI text (`name = value` lines with a comment per key),
// readable by LoadSettingsIni. Written to DIR/config.ini at the start of a run.
std::string SettingsToIni(const TrainerSettings& s);

// Parses `name = value` lines ('#' comments, no sections) over s; unknown
// keys and bad values throw std::invalid_argument naming the file and line.
void LoadSettingsIni(const std::string& text, const std::string& file_name, TrainerSettings* s);

// Sets the setting called name (as VisitSettings names it; '_' accepted for
// '-') from text. Throws std::invalid_argument for an unknown name or a bad value.
void ApplySetting(const std::string& name, const std::string& text, TrainerSettings* s);

// Comma-separated integers ("256,256"); throws naming `name` on bad input.
std::vector<int> ParseIntList(const std::string& text, const std::string& name);
std::string FormatIntList(const std::vector<int>& v);

// TrainerSettings::eps_study's resolutions (empty for none); throws naming
// eps_study for an item that is not a number in [1e-9, 1e9] or for more than kMaxStudyResolutions.
inline constexpr int kMaxStudyResolutions = 16;
std::vector<double> EpsStudyResolutions(const TrainerSettings& s);

// The resolution of a run's model errors: eps_resolution in its units, or, with `auto`, the env's.
envs::ModelErrorResolution EpsResolutionOf(const TrainerSettings& settings, const envs::EnvSpec& env);

}  // namespace m3po::agent
