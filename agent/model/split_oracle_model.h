// Half oracle, half learned (`--model oracle-reward` and `--model oracle-dynamics`):
// a diagnostic that splits the learned model's error into its reward part and its
// next-observation part. Each branch step is drawn from both the learned model
// and the true dynamics (agent/model/oracle_model.h); the reward comes from one
// and o_{t+1} from the other.
//
// Only one-step branches (k = 1) are exact: after the first step the oracle has
// followed the true next state and the learned model its own prediction, so a
// deeper step would pair a reward and an observation of different states. The
// trainer's settings refuse these models with any other k schedule.
//
// Fit, the estimators' ensemble (dynamics()) and the checkpoint are the learned
// model's, plus the oracle's record of D_env; the oracle draws no randomness, so
// the learned model sees the same rng stream as without the oracle.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "agent/model/rollout_model.h"

namespace m3po::agent {

class SplitOracleModel final : public RolloutModel {
 public:
  // Which part of a step the true dynamics supply.
  enum class TruePart { kReward, kNextObs };

  SplitOracleModel(std::unique_ptr<RolloutModel> learned, std::unique_ptr<RolloutModel> oracle, TruePart true_part);

  ModelFitStats Fit(const EpisodeStore& d_env, const std::vector<long>& fit_steps, std::mt19937_64& rng) override;
  void BeforeEnvStep(const envs::Env& env, const Eigen::VectorXd& action) override;
  void BeginBranches(const EpisodeStore& d_env, const std::vector<StepIndex>& starts) override;
  void Sample(const HistoryWindows& windows, const Eigen::MatrixXf& obs, const Eigen::MatrixXf& actions,
              std::mt19937_64& rng, Eigen::MatrixXf* next_obs, Eigen::VectorXf* rewards) override;
  DynamicsModel* dynamics() override { return learned_->dynamics(); }
  std::string EncodeState() override;
  void DecodeState(const std::string& bytes, const std::string& what) override;

 private:
  std::unique_ptr<RolloutModel> learned_;
  std::unique_ptr<RolloutModel> oracle_;
  TruePart true_part_;
  Eigen::MatrixXf true_next_obs_;
  Eigen::VectorXf true_rewards_;
};

}  // namespace m3po::agent
