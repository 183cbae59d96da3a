// The environment interface every m3po simulator implements: a POMDP whose
// hidden task (goal direction, crippled leg, physical parameters) changes
// within an episode (paper section 7 and A.11). The agent sees only
// observations and rewards; TaskInfo is for logging and analysis.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "common/byte_io.h"

namespace m3po::envs {

// What an environment is a copy of, and where it departs from that copy
// (docs/envs.md has the reasons); `m3po env info` prints both.
struct EnvReference {
  std::string follows;                  // The reference implementation (repository, file, class), or
                                        // "none: ..." for m3po's own tasks.
  std::vector<std::string> deviations;  // Every departure that remains, one sentence each.
};

// The resolution s of the smoothed-TV model errors (estimators/model_error.h): in target units,
// or, where the outputs' scales differ by orders of magnitude, times each output's std.
struct ModelErrorResolution {
  double s = 0.1;
  bool per_std = false;  // s times each output's std over D_env, else in target units.
};

// Static description of an environment. Every field is fixed after construction.
struct EnvSpec {
  std::string name;                 // Registry name, e.g. "halfcheetah-fwd-bwd".
  int obs_dim = 0;                  // Length of every observation.
  int act_dim = 0;                  // Length of every action.
  Eigen::VectorXd action_low;       // (act_dim) lower action bounds.
  Eigen::VectorXd action_high;      // (act_dim) upper action bounds.
  int episode_steps = 0;            // An episode is truncated after this many steps.
  double dt = 0.0;                  // Simulated seconds per env step (timestep * frame_skip).
  int frame_skip = 1;               // Physics steps per env step (1 for pure C++ envs).
  double timestep = 0.0;            // Seconds per physics step.
  std::string task_process;         // One sentence: what the hidden task is and when it changes.
  EnvReference reference;           // The implementation this env follows and its deviations.
  // The resolution at which the smoothed-TV model errors stay off their caps on this env's
  // outputs (docs/estimators.md, "The choice").
  ModelErrorResolution model_error_resolution;
};

// The hidden task, for logging only (the agent must not read it).
struct TaskInfo {
  int id = 0;               // Discrete task index (direction, leg) or the redraw count for continuous tasks.
  std::string description;  // Short human-readable form, e.g. "forward" or "torso x1.52, friction x0.71".
  bool switched = false;    // True on the step at which the task changed (the step ran under the new task).
};

// What Step returns. A reference to it stays valid until the next Step or Reset.
struct StepResult {
  Eigen::VectorXd obs;       // (obs_dim) observation after the step.
  double reward = 0.0;       // Full reward r_t.
  double task_reward = 0.0;  // The part of reward that depends on the hidden task (e.g. velocity along
                             // the current direction); for tests and logs.
  bool terminated = false;   // The env's termination rule held (IsTerminalState; IsTerminal(obs) unless
                             // the env says otherwise), or the physics blew up.
  bool truncated = false;    // episode_steps reached without termination.
  bool physics_error = false;  // NaN/huge state or a MuJoCo warning: obs is the last finite one, reward 0.
  TaskInfo task;             // The hidden task this step ran under.
};

// Abstract environment with a fixed episode lifecycle: Reset(seed), then Step
// until terminated or truncated, then Reset again. Not thread-safe; use one
// instance per thread. Deterministic: the same seed and actions give
// bit-identical results, also after SaveState/RestoreState.
class Env {
 public:
  virtual ~Env() = default;
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  const EnvSpec& Spec() const { return spec_; }

  // Starts an episode: seeds the env's own generator with seed, draws the
  // initial state and hidden task, and returns the first observation.
  Eigen::VectorXd Reset(uint64_t seed);

  // Advances one env step. The action must have act_dim finite entries
  // (otherwise std::invalid_argument naming the entry); entries outside
  // [action_low, action_high] are clipped. Throws std::logic_error before the
  // first Reset or after the episode ended.
  const StepResult& Step(const Eigen::Ref<const Eigen::VectorXd>& action);

  // The env's termination rule as a function of an observation alone, so the
  // same rule can be applied inside model rollouts. False for envs that never
  // terminate (point-mass, half-cheetah). obs must have obs_dim entries.
  // Step's `terminated` is this rule, except where the env's rule reads state
  // the observation does not show (IsTerminalState below; the hopper).
  virtual bool IsTerminal(const Eigen::Ref<const Eigen::VectorXd>& obs) const = 0;

  // The task the next Step will run under unless it switches first.
  const TaskInfo& Task() const { return task_; }
  int StepCount() const { return step_count_; }

  // Serialises everything Step depends on (physics, step counter, task
  // process, the generator) so that RestoreState continues bit-identically.
  // RestoreState throws std::invalid_argument for a state of another env or a
  // truncated/corrupt buffer; after such a throw the env may be half-restored
  // and must be Reset (or restored from a good state) before stepping.
  std::vector<uint8_t> SaveState() const;
  void RestoreState(const std::vector<uint8_t>& state);

 protected:
  // switch_min_steps/switch_max_steps: the task is redrawn after a number of
  // steps drawn uniformly from [min, max]; 0, 0 disables switching within an episode.
  Env(EnvSpec spec, int switch_min_steps, int switch_max_steps);

  // Draws the initial state and writes the first observation into obs (sized obs_dim).
  virtual void ResetState(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> obs) = 0;
  // Draws a new hidden task into task (initial: at Reset; otherwise a switch,
  // which must change the task) and applies it to the dynamics.
  virtual void DrawTask(std::mt19937_64& rng, bool initial, TaskInfo& task) = 0;
  // Advances the dynamics under the clipped, finite action; fills
  // out.obs/reward/task_reward and sets out.physics_error on a blow-up.
  virtual void StepState(const Eigen::VectorXd& action, StepResult& out) = 0;
  // Whether the state StepState just reached ends the episode; obs is its
  // observation (physics blow-ups are handled before this is asked). Default:
  // IsTerminal(obs). Overridden only where the reference rule reads what the
  // observation hides: Gym's Hopper-v4 bounds the unclipped joint velocities,
  // its observation clips them to +-10.
  virtual bool IsTerminalState(const Eigen::VectorXd& obs) const { return IsTerminal(obs); }
  virtual void SaveDerived(common::ByteWriter& w) const = 0;
  virtual void RestoreDerived(common::ByteReader& r) = 0;

  EnvSpec spec_;

 private:
  void RestoreFrom(common::ByteReader& r);  // RestoreState's body; FormatError for a bad buffer.
  int DrawSwitchInterval();

  int switch_min_steps_;
  int switch_max_steps_;
  std::mt19937_64 rng_;
  TaskInfo task_;
  StepResult result_;
  Eigen::VectorXd action_;    // (act_dim) clipped action buffer.
  Eigen::VectorXd last_obs_;  // (obs_dim) last finite observation.
  int step_count_ = 0;
  int steps_to_switch_ = 0;   // Steps until the next redraw; 0 when switching is off.
  bool started_ = false;
  bool done_ = false;
};

}  // namespace m3po::envs
