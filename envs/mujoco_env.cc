#include "envs/mujoco_env.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace m3po::envs {
namespace {

void Require(bool ok, const char* name, const std::string& range, double value) {
  if (!ok) {
    throw std::invalid_argument(std::string("MujocoEnvSettings.") + name + " must be " + range + " (got " +
                                std::to_string(value) + ")");
  }
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", s);
  return buf;
}

// The countdown's range in env steps under the settings' clock; {0, 0} for kNever.
std::pair<int, int> SwitchSteps(const MujocoEnvSettings& s, double dt) {
  s.Validate();  // Before the arithmetic: MakeSpec, which validates too, may run after this.
  switch (s.switch_clock) {
    case SwitchClock::kNever:
      return {0, 0};
    case SwitchClock::kSteps:
      return {s.switch_min_steps, s.switch_max_steps};
    case SwitchClock::kSimulatedTime:
      break;
  }
  const long lo = std::lround(s.switch_min_seconds / dt), hi = std::lround(s.switch_max_seconds / dt);
  Require(lo >= 1, "switch_min_seconds", ">= half an env step (dt = " + Seconds(dt) + " s)", s.switch_min_seconds);
  Require(hi <= std::numeric_limits<int>::max(), "switch_max_seconds", "at most 2^31 env steps", s.switch_max_seconds);
  return {static_cast<int>(lo), static_cast<int>(hi)};
}

double EnvStep(const MujocoEnvDefinition& def, const mjModel& m) { return m.opt.timestep * def.frame_skip; }

EnvSpec MakeSpec(const MujocoEnvDefinition& def, const mjModel& m, const MujocoEnvSettings& s) {
  s.Validate();
  if (def.frame_skip < 1) throw std::invalid_argument("env '" + def.name + "': frame_skip must be >= 1");
  EnvSpec spec;
  spec.name = def.name;
  spec.obs_dim = def.obs_dim;
  spec.act_dim = m.nu;
  spec.action_low.resize(m.nu);
  spec.action_high.resize(m.nu);
  for (int i = 0; i < m.nu; ++i) {
    if (!m.actuator_ctrllimited[i]) {
      throw std::invalid_argument("env '" + spec.name + "': actuator " + std::to_string(i) + " has no ctrlrange");
    }
    spec.action_low[i] = m.actuator_ctrlrange[2 * i];
    spec.action_high[i] = m.actuator_ctrlrange[2 * i + 1];
  }
  spec.episode_steps = s.episode_steps;
  spec.frame_skip = def.frame_skip;
  spec.timestep = m.opt.timestep;
  spec.dt = EnvStep(def, m);
  spec.task_process = def.task;
  spec.reference = def.reference;
  // Joint positions, velocities up to ~10 and contact terms share one output vector: s = 1 output
  // std kept eps_m and eps_m' inside (0.05, 0.95) in every measured epoch on halfcheetah-fwd-bwd
  // and ant-fwd-bwd (docs/estimators.md); the other MuJoCo tasks take the same rule unmeasured.
  spec.model_error_resolution = {1.0, true};
  const auto [lo, hi] = SwitchSteps(s, spec.dt);
  if (s.switch_clock != SwitchClock::kNever) {
    spec.task_process += " after every U{" + std::to_string(lo) + ".." + std::to_string(hi) + "} steps (" +
                         Seconds(lo * spec.dt) + "-" + Seconds(hi * spec.dt) + " s of simulated time)";
  }
  // What every MuJoCo env here does differently from its Python reference.
  if (!def.reference_mujoco.empty()) {
    spec.reference.deviations.push_back("MuJoCo 2.2.2, not the reference's " + def.reference_mujoco +
                                        ": the same model, other rounding");
  }
  spec.reference.deviations.push_back(
      "random numbers from std::mt19937_64, not NumPy: a seed gives other starts, from the same distributions");
  spec.reference.deviations.push_back(
      "actions outside the bounds are clipped before any control cost (the reference charges the raw action; the "
      "same for every action inside the bounds)");
  spec.reference.deviations.push_back(
      "a physics blow-up (a state entry beyond 1e4 or a MuJoCo warning) ends the episode with reward 0; the "
      "reference has no such guard");
  if (s.switch_clock == SwitchClock::kSteps) {
    spec.reference.deviations.push_back(
        "task switches timed in env steps (switch_clock = kSteps), not around every 15 s of simulated time "
        "(paper A.11)");
  }
  return spec;
}

}  // namespace

void MujocoEnvSettings::Validate() const {
  Require(episode_steps >= 1, "episode_steps", ">= 1", episode_steps);
  if (switch_clock == SwitchClock::kSimulatedTime) {
    Require(switch_min_seconds > 0 && std::isfinite(switch_min_seconds), "switch_min_seconds", "> 0",
            switch_min_seconds);
    Require(switch_max_seconds >= switch_min_seconds && std::isfinite(switch_max_seconds), "switch_max_seconds",
            ">= switch_min_seconds", switch_max_seconds);
  } else if (switch_clock == SwitchClock::kSteps) {
    Require(switch_min_steps >= 1, "switch_min_steps", ">= 1", switch_min_steps);
    Require(switch_max_steps >= switch_min_steps, "switch_max_steps", ">= switch_min_steps", switch_max_steps);
  }
  Require(qpos_noise.scale >= 0 && std::isfinite(qpos_noise.scale), "qpos_noise.scale", ">= 0", qpos_noise.scale);
  Require(qvel_noise.scale >= 0 && std::isfinite(qvel_noise.scale), "qvel_noise.scale", ">= 0", qvel_noise.scale);
}

MujocoEnvSettings ReferenceSettings(const ResetNoise& qpos_noise, const ResetNoise& qvel_noise, SwitchClock clock) {
  MujocoEnvSettings s;
  s.switch_clock = clock;
  s.qpos_noise = qpos_noise;
  s.qvel_noise = qvel_noise;
  return s;
}

double SquaredExternalForces(const mjModel& m, const mjData& d, double clip) {
  double sum = 0.0;
  for (int i = 0; i < 6 * m.nbody; ++i) {
    const double c = std::clamp(d.cfrc_ext[i], -clip, clip);
    sum += c * c;
  }
  return sum;
}

MujocoEnv::MujocoEnv(const MujocoEnvDefinition& definition, const MujocoEnvSettings& settings)
    : MujocoEnv(definition, LoadModelFile(definition.asset), settings) {}

MujocoEnv::MujocoEnv(const MujocoEnvDefinition& definition, ModelPtr model, const MujocoEnvSettings& settings)
    : Env(MakeSpec(definition, *model, settings), SwitchSteps(settings, EnvStep(definition, *model)).first,
          SwitchSteps(settings, EnvStep(definition, *model)).second),
      settings_(settings),
      model_(std::move(model)),
      data_(MakeData(model_.get())) {
  ctrl_.setZero(model_->nu);
  init_qpos_ = Eigen::Map<const Eigen::VectorXd>(model_->qpos0, model_->nq);
  if (model_->njnt > 0 && model_->jnt_type[0] == mjJNT_FREE) root_y_index_ = 1;
}

void MujocoEnv::TrackSubtreeCom(const std::string& body) {
  com_body_ = mj_name2id(model_.get(), mjOBJ_BODY, body.c_str());
  if (com_body_ < 0) throw std::invalid_argument("env '" + spec_.name + "': no body named " + body);
}

void MujocoEnv::StartFromNumeric(const std::string& name) {
  const int id = mj_name2id(model_.get(), mjOBJ_NUMERIC, name.c_str());
  if (id < 0 || model_->numeric_size[id] != model_->nq) {
    throw std::invalid_argument("env '" + spec_.name + "': the model has no numeric '" + name + "' of nq = " +
                                std::to_string(model_->nq) + " entries");
  }
  init_qpos_ = Eigen::Map<const Eigen::VectorXd>(model_->numeric_data + model_->numeric_adr[id], model_->nq);
}

void MujocoEnv::ActionToCtrl(const Eigen::VectorXd& action, Eigen::Ref<Eigen::VectorXd> ctrl) const {
  ctrl = action;
}

void MujocoEnv::ResetState(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> obs) {
  mj_resetData(model_.get(), data_.get());
  // One distribution object per vector, each reused across its entries.
  const auto fill = [&rng](const ResetNoise& noise, int n, mjtNum* out) {
    std::uniform_real_distribution<double> u(-noise.scale, noise.scale);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 0; i < n; ++i) out[i] += noise.kind == ResetNoise::Kind::kUniform ? u(rng) : noise.scale * g(rng);
  };
  Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = init_qpos_;
  Eigen::Map<Eigen::VectorXd>(data_->qvel, model_->nv).setZero();
  fill(settings_.qpos_noise, model_->nq, data_->qpos);
  fill(settings_.qvel_noise, model_->nv, data_->qvel);
  // As Gym's MujocoEnv.set_state (gym/envs/mujoco/mujoco_env.py): mj_forward
  // makes every derived quantity that of the drawn state, qacc_warmstart
  // included, where the next mj_step's constraint solve begins. Without it a
  // start with an active constraint (a joint at its limit, a contact) steps
  // differently from Gym's in the last bits, and chaos grows that (docs/envs.md,
  // MujocoEnvSettings).
  mj_forward(model_.get(), data_.get());
  // The first step runs its own position stage, as mj_step after Gym's
  // set_state does (a free joint's quaternion, normalised by mj_forward, is
  // normalised once more there, which can move its last bit).
  positions_fresh_ = false;
  Observe(obs);
}

bool MujocoEnv::StateIsSane() const {
  for (int i = 0; i < model_->nq; ++i) {
    if (!std::isfinite(data_->qpos[i]) || std::abs(data_->qpos[i]) > kMaxStateMagnitude) return false;
  }
  for (int i = 0; i < model_->nv; ++i) {
    if (!std::isfinite(data_->qvel[i]) || std::abs(data_->qvel[i]) > kMaxStateMagnitude) return false;
  }
  return true;
}

Eigen::Vector2d MujocoEnv::TrackedPoint() const {
  if (com_body_ >= 0) return {data_->subtree_com[3 * com_body_], data_->subtree_com[3 * com_body_ + 1]};
  return {data_->qpos[0], root_y_index_ >= 0 ? data_->qpos[root_y_index_] : 0.0};
}

int MujocoEnv::Warnings() const {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += data_->warning[i].number;
  return n;
}

void MujocoEnv::RunPositionStageAhead() {
  warnings_before_fresh_ = Warnings();
  fresh_qpos_ = Qpos();
  mj_fwdPosition(model_.get(), data_.get());
  // mj_kinematics normalises free and ball joints' quaternions in qpos itself;
  // mj_step would do that at the start of the next step, so the state this
  // step ends in keeps mj_step's qpos and the normalised one waits for reuse.
  normalized_qpos_ = Qpos();
  Eigen::Map<Eigen::VectorXd>(data_->qpos, model_->nq) = fresh_qpos_;
  positions_fresh_ = true;
}

Eigen::Vector2d MujocoEnv::FirstStepFromPositions() {
  // mj_step is mj_checkPos, mj_checkVel, mj_forward, mj_checkAcc and the
  // integrator; mj_forward's first stage is mj_fwdPosition.
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_checkPos(m, d);
  mj_checkVel(m, d);
  const bool reuse = positions_fresh_ && !Task().switched && Qpos() == fresh_qpos_;
  if (reuse) {
    Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = normalized_qpos_;
  } else {
    mj_fwdPosition(m, d);
  }
  positions_fresh_ = false;
  const Eigen::Vector2d start = TrackedPoint();
  mj_forwardSkip(m, d, mjSTAGE_POS, 0);
  mj_checkAcc(m, d);
  if (m->opt.integrator == mjINT_RK4) {
    mj_RungeKutta(m, d, 4);
  } else {
    mj_Euler(m, d);
  }
  return start;
}

void MujocoEnv::StepState(const Eigen::VectorXd& action, StepResult& out) {
  ActionToCtrl(action, ctrl_);
  Eigen::Map<Eigen::VectorXd>(data_->ctrl, model_->nu) = ctrl_;
  const bool tracks_com = com_body_ >= 0;
  // The warnings of a position stage run ahead at the end of the last step belong to this one.
  const int warnings_before = tracks_com && positions_fresh_ ? warnings_before_fresh_ : Warnings();
  Eigen::Vector2d before;
  if (tracks_com) {
    before = FirstStepFromPositions();
  } else {
    before = TrackedPoint();
    mj_step(model_.get(), data_.get());
  }
  for (int k = 1; k < spec_.frame_skip; ++k) mj_step(model_.get(), data_.get());
  // MuJoCo resets the state itself on a bad qacc and raises a warning; either
  // that or a NaN/huge state ends the episode (Env::Step sets terminated).
  if (Warnings() != warnings_before || !StateIsSane()) {
    out.physics_error = true;
    return;
  }
  // Contact forces first: they belong to the positions mj_step left, which the
  // position stage below replaces.
  if (external_forces_) mj_rnePostConstraint(model_.get(), data_.get());
  if (tracks_com) RunPositionStageAhead();
  Observe(out.obs);
  Reward((TrackedPoint() - before) / spec_.dt, ctrl_, out);
}

void MujocoEnv::RefreshConstants() {
  const int nq = model_->nq, nv = model_->nv, na = model_->na, nu = model_->nu;
  save_qpos_ = Eigen::Map<Eigen::VectorXd>(data_->qpos, nq);
  save_qvel_ = Eigen::Map<Eigen::VectorXd>(data_->qvel, nv);
  save_act_ = Eigen::Map<Eigen::VectorXd>(data_->act, na);
  save_ctrl_ = Eigen::Map<Eigen::VectorXd>(data_->ctrl, nu);
  save_warm_ = Eigen::Map<Eigen::VectorXd>(data_->qacc_warmstart, nv);
  const mjtNum time = data_->time;
  mjWarningStat warnings[mjNWARNING];
  for (int i = 0; i < mjNWARNING; ++i) warnings[i] = data_->warning[i];
  mj_setConst(model_.get(), data_.get());  // Runs the model at qpos0: overwrites the state.
  Eigen::Map<Eigen::VectorXd>(data_->qpos, nq) = save_qpos_;
  Eigen::Map<Eigen::VectorXd>(data_->qvel, nv) = save_qvel_;
  Eigen::Map<Eigen::VectorXd>(data_->act, na) = save_act_;
  Eigen::Map<Eigen::VectorXd>(data_->ctrl, nu) = save_ctrl_;
  Eigen::Map<Eigen::VectorXd>(data_->qacc_warmstart, nv) = save_warm_;
  data_->time = time;
  for (int i = 0; i < mjNWARNING; ++i) data_->warning[i] = warnings[i];
}

void MujocoEnv::SaveDerived(common::ByteWriter& w) const {
  w.Tag("mujoco");
  w.Double(data_->time);
  w.Doubles(data_->qpos, model_->nq);
  w.Doubles(data_->qvel, model_->nv);
  w.Doubles(data_->act, model_->na);
  w.Doubles(data_->ctrl, model_->nu);
  w.Doubles(data_->qacc_warmstart, model_->nv);
  for (int i = 0; i < mjNWARNING; ++i) {
    w.Int(data_->warning[i].lastinfo);
    w.Int(data_->warning[i].number);
  }
  w.Tag("task");
  SaveTask(w);
}

void MujocoEnv::RestoreDerived(common::ByteReader& r) {
  r.Tag("mujoco");
  mj_resetData(model_.get(), data_.get());
  const double time = r.Double();
  r.Doubles(data_->qpos, model_->nq);
  r.Doubles(data_->qvel, model_->nv);
  r.Doubles(data_->act, model_->na);
  r.Doubles(data_->ctrl, model_->nu);
  r.Doubles(data_->qacc_warmstart, model_->nv);
  data_->time = time;
  // MuJoCo's warning counters (a step compares their sum before and after):
  // within int, and a count >= 0 no larger than a run could have raised.
  for (int i = 0; i < mjNWARNING; ++i) {
    const int64_t lastinfo = r.Int(), number = r.Int();
    if (lastinfo < std::numeric_limits<int>::min() || lastinfo > std::numeric_limits<int>::max() || number < 0 ||
        number > kMaxWarningCount) {
      throw std::invalid_argument("env '" + spec_.name + "': saved state: MuJoCo warning counter " +
                                  std::to_string(i) + " out of range");
    }
    data_->warning[i].lastinfo = static_cast<int>(lastinfo);
    data_->warning[i].number = static_cast<int>(number);
  }
  r.Tag("task");
  RestoreTask(r);  // May call RefreshConstants, which keeps the state just restored.
  positions_fresh_ = false;  // The next step runs the position stage itself.
}

}  // namespace m3po::envs
