// Env steps per second for every environment, next to raw mj_step on the same
// physics in the same run (the target: wrapper overhead < 10% of physics).
// Usage: envs_bench [steps_per_env=5000] [seed=1] [env name: only this one]. Each measurement is the
// best of 3 interleaved repetitions.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "envs/mujoco_env.h"
#include "envs/registry.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace e = m3po::envs;

constexpr int kRepetitions = 3;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Pre-drawn uniform actions, so both loops spend no time on random numbers.
Eigen::MatrixXd Actions(const e::EnvSpec& spec, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd a(spec.act_dim, n);
  for (int t = 0; t < n; ++t) {
    for (int i = 0; i < spec.act_dim; ++i) {
      a(i, t) = std::uniform_real_distribution<double>(spec.action_low[i], spec.action_high[i])(rng);
    }
  }
  return a;
}

// What the raw loop needs to redo the wrapper's physics: from step `at` on,
// this model (the task's parameters as the env set them), and at an episode
// start this state.
struct Change {
  int at = 0;
  e::ModelPtr model;
  bool reset = false;
  std::vector<double> qpos, qvel, warmstart;
};

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 5000;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  if (steps < 1) {
    std::fprintf(stderr, "envs_bench: steps must be >= 1\n");
    return 1;
  }
  std::printf("envs_bench: %d env steps per environment, random actions, seed %llu\n", steps,
              static_cast<unsigned long long>(seed));
  std::printf("%-22s %12s %14s %16s %10s\n", "env", "env steps/s", "us/env step", "raw us/env step", "overhead");
  const std::string only = argc > 3 ? argv[3] : "";
  for (const std::string& name : e::EnvNames()) {
    if (!only.empty() && name != only) continue;
    auto env = e::MakeEnv(name);
    const Eigen::MatrixXd actions = Actions(env->Spec(), steps, seed);
    auto* mj = dynamic_cast<e::MujocoEnv*>(env.get());
    // The recorded run: episode starts, task switches and the controls the env
    // wrote (crippled legs masked), so the raw loop replays the same physics.
    std::vector<Change> changes;
    Eigen::MatrixXd ctrl;
    if (mj) ctrl.resize(mj->Model().nu, steps);
    const auto remember = [&](int t, bool reset) {
      Change c;
      c.at = t;
      c.model.reset(mj_copyModel(nullptr, &mj->Model()));
      c.reset = reset;
      const mjData& d = mj->Data();
      const int nq = mj->Model().nq, nv = mj->Model().nv;
      if (reset) {
        c.qpos.assign(d.qpos, d.qpos + nq);
        c.qvel.assign(d.qvel, d.qvel + nv);
        c.warmstart.assign(d.qacc_warmstart, d.qacc_warmstart + nv);
      }
      changes.push_back(std::move(c));
    };
    const auto run_env = [&](bool record) {
      env->Reset(seed);
      if (record && mj) remember(0, true);
      uint64_t episode = 0;
      const auto t0 = Clock::now();
      for (int t = 0; t < steps; ++t) {
        const e::StepResult& r = env->Step(actions.col(t));
        if (record && mj) {
          ctrl.col(t) = Eigen::Map<const Eigen::VectorXd>(mj->Data().ctrl, mj->Model().nu);
          if (r.task.switched) remember(t, false);
        }
        if (r.terminated || r.truncated) {
          env->Reset(seed + (++episode));
          if (record && mj) remember(t + 1, true);
        }
      }
      return Seconds(t0, Clock::now());
    };
    // Raw physics: for every step the recorded ctrl copied in and frame_skip
    // mj_steps, nothing else; models and episode starts switched where the env's were.
    e::DataPtr d = mj ? e::MakeData(&mj->Model()) : nullptr;
    const auto run_raw = [&] {
      const int skip = env->Spec().frame_skip;
      const mjModel* m = changes.front().model.get();
      size_t next = 0;
      const auto t0 = Clock::now();
      for (int t = 0; t < steps; ++t) {
        // A switch recorded on step t changed the model before that step's physics.
        for (; next < changes.size() && changes[next].at == t; ++next) {
          const Change& c = changes[next];
          m = c.model.get();
          if (c.reset) {
            mj_resetData(m, d.get());
            std::copy(c.qpos.begin(), c.qpos.end(), d->qpos);
            std::copy(c.qvel.begin(), c.qvel.end(), d->qvel);
            std::copy(c.warmstart.begin(), c.warmstart.end(), d->qacc_warmstart);
          }
        }
        for (int i = 0; i < m->nu; ++i) d->ctrl[i] = ctrl(i, t);
        for (int k = 0; k < skip; ++k) mj_step(m, d.get());
      }
      return Seconds(t0, Clock::now());
    };
    // Interleaved repetitions, best of each: the machine is shared, and the
    // minimum is the least disturbed measurement of the same work.
    double env_s = run_env(true), raw_s = mj ? run_raw() : 0.0;
    for (int rep = 1; rep < kRepetitions; ++rep) {
      env_s = std::min(env_s, run_env(false));
      if (mj) raw_s = std::min(raw_s, run_raw());
    }
    if (!mj) {
      std::printf("%-22s %12.0f %14.3f %16s %10s\n", name.c_str(), steps / env_s, 1e6 * env_s / steps, "-", "-");
      continue;
    }
    std::printf("%-22s %12.0f %14.3f %16.3f %9.1f%%\n", name.c_str(), steps / env_s, 1e6 * env_s / steps,
                1e6 * raw_s / steps, 100.0 * (env_s - raw_s) / raw_s);
  }
  return 0;
}
