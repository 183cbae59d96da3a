// Point-mass episodes recorded into D_env and an oracle model as the trainer
// records them, with the environment's own results kept to compare with.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "agent/data/episode_store.h"
#include "agent/model/oracle_model.h"
#include "envs/registry.h"

namespace m3po::agent {

// Every recorded step as a one-step branch with its real action.
struct OneStepBranches {
  std::vector<StepIndex> starts;
  Eigen::MatrixXf obs, act;
};

// Two point-mass episodes of `steps` uniformly random steps; `also`, when
// given, is handed every step before it is taken, as the trainer does.
struct Recorded {
  std::unique_ptr<envs::Env> env = envs::MakeEnv("point-mass");
  WindowLayout layout{env->Spec().obs_dim, env->Spec().act_dim, 4};
  EpisodeStore d_env{layout};
  OracleModel oracle{"point-mass"};
  std::vector<Eigen::VectorXd> actions, next_obs;
  std::vector<double> rewards;

  explicit Recorded(int steps, RolloutModel* also = nullptr) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int e = 0; e < 2; ++e) {
      d_env.BeginEpisode(env->Reset(100 + e).cast<float>());
      for (int t = 0; t < steps; ++t) {
        Eigen::VectorXd a(layout.act_dim);
        for (int d = 0; d < layout.act_dim; ++d) a(d) = u(rng);
        oracle.BeforeEnvStep(*env, a);
        if (also) also->BeforeEnvStep(*env, a);
        const envs::StepResult& r = env->Step(a);
        d_env.Append(a.cast<float>(), static_cast<float>(r.reward), r.obs.cast<float>(), r.terminated);
        actions.push_back(a);
        next_obs.push_back(r.obs);
        rewards.push_back(r.reward);
      }
    }
  }

  OneStepBranches Branches() const {
    const long n = d_env.NumSteps();
    OneStepBranches b{{}, Eigen::MatrixXf(n, layout.obs_dim), Eigen::MatrixXf(n, layout.act_dim)};
    for (long i = 0; i < n; ++i) {
      b.starts.push_back(d_env.StepAt(i));
      b.obs.row(i) = d_env.Observation(b.starts[i].episode, b.starts[i].t).transpose();
      b.act.row(i) = actions[i].transpose().cast<float>();
    }
    return b;
  }
};

}  // namespace m3po::agent
