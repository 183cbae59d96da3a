// L2A's meta-learned dynamics model (GrBAL, Nagabandi et al. 2019; code
// iclavera/learning_to_adapt, MetaMLPDynamicsModel): an MLP on the
// normalised (o, a) that predicts the normalised (o' - o, r), meta-trained
// with MAML so that one gradient step on the last M transitions of a
// trajectory adapts it to the task those transitions came from.
//
// Training data (the repository's _get_batch). A meta-batch holds
// meta_batch_size segments of M + K consecutive steps, each from an episode
// drawn uniformly and a start drawn uniformly inside it; the first M steps
// are the inner (adaptation) data, the following K the outer loss.
// Normalisation (its compute_normalization): mean and standard deviation of
// o, a, o' - o and r over all of D_env, recomputed at every MetaTrain.
// Early stopping (its fit): after every epoch the post-adaptation loss on
// validation segments updates a rolling average with persistence p; training
// stops when the average rises.
//
// The reward output is m3po's addition: L2A's MPC scores predicted
// observations with the environment's reward function, but in the paper's
// tasks the reward depends on the hidden task, so the model predicts r too
// and the inner step adapts it from the rewards the agent has seen
// (docs/trainer.md, "l2a").
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "agent/data/episode_store.h"
#include "agent/model/maml_network.h"
#include "agent/model/rollout_model.h"
#include "agent/nn/adam.h"

namespace m3po::agent {

struct MamlSettings {
  std::vector<int> hidden = {128, 128};  // The repository uses 512, 512: shrunk so one MPPI action
                                         // fits 10 ms on one core (docs/performance.md).
  std::string activation = "relu";       // relu (the repository's) or tanh.
  double inner_lr = 0.01;                // alpha of the inner step (repository).
  double lr = 1e-3;                      // Adam on the meta-objective (repository).
  int meta_batch_size = 20;              // Segments per meta-gradient step (repository).
  int past = 16;                         // M: transitions the inner step adapts on (adapt_batch_size).
  int future = 16;                       // K: following transitions of the outer loss (the repository: K = M).
  int max_epochs = 100;                  // Passes per MetaTrain before early stopping (dynamic_model_epochs).
  double valid_split = 0.1;              // Share of episodes held out for early stopping (repository).
  double persistence = 0.99;             // Of the validation loss's rolling average (repository).
  int first_order = 0;                   // 1: FOMAML (drops the Hessian term); 0: second order, as the repository.

  // Throws std::invalid_argument naming the parameter and its range.
  void Validate() const;
};

// n transitions (o, a, r, o'), row i one transition.
struct TransitionRows {
  Eigen::MatrixXf obs, action, next_obs;  // (n x obs_dim), (n x act_dim), (n x obs_dim).
  Eigen::VectorXf reward;                 // (n).
  void Resize(int n, int obs_dim, int act_dim);
  int rows() const { return static_cast<int>(obs.rows()); }
};

class MamlModel {
 public:
  MamlModel(int obs_dim, int act_dim, const MamlSettings& settings, std::uint64_t seed);
  MamlModel(const MamlModel&) = delete;  // Adam holds pointers into this object.
  MamlModel& operator=(const MamlModel&) = delete;

  // Meta-trains from the current parameters on segments of D_env's episodes
  // (see the file comment), drawing only from rng. Episodes shorter than
  // M + K are not used; with none long enough it returns without a step
  // (gradient_steps = 0). Losses are the mean post-adaptation squared error
  // in normalised units. A non-finite loss or parameter restores the
  // parameters from before the call and returns finite = false.
  ModelFitStats MetaTrain(const EpisodeStore& d_env, std::mt19937_64& rng);

  // *adapted = theta after one inner step on rows (the last M transitions
  // of the current episode, or fewer); with no rows, theta itself.
  void Adapt(const TransitionRows& rows, MamlParams<float>* adapted);
  // Predicts o' and r for each row of (obs, action) under parameters p.
  // Allocates only when the row count changes.
  void Predict(const MamlParams<float>& p, const Eigen::Ref<const Eigen::MatrixXf>& obs,
               const Eigen::Ref<const Eigen::MatrixXf>& action, Eigen::MatrixXf* next_obs, Eigen::VectorXf* reward);
  // Mean squared error of p on rows in normalised units (the training loss).
  double Loss(const MamlParams<float>& p, const TransitionRows& rows);

  const MamlParams<float>& params() const { return params_; }
  const MamlSettings& settings() const { return settings_; }

  // Parameters, Adam's moments and step, and the normalisation.
  std::string EncodeState();
  void DecodeState(const std::string& bytes, const std::string& what);

 private:
  // x = normalised [o | a], t = normalised [o' - o | r].
  void Inputs(const Eigen::Ref<const Eigen::MatrixXf>& obs, const Eigen::Ref<const Eigen::MatrixXf>& action,
              nn::Matrix<float>* x) const;
  void Targets(const TransitionRows& rows, nn::Matrix<float>* t) const;
  void ComputeNormalisation(const EpisodeStore& d_env);
  // Fills segment rows [M + K] of (episode, start) into x_seg_/t_seg_.
  void FillSegment(const EpisodeStore& d_env, int episode, int start);
  // Mean post-adaptation loss of `count` random segments from episodes (no step).
  double ValidationLoss(const EpisodeStore& d_env, const std::vector<int>& episodes, int count,
                        std::mt19937_64& rng);
  nn::ParamList<float> StateList();

  int obs_dim_, act_dim_;
  MamlSettings settings_;
  MamlNetwork<float> net_;
  MamlParams<float> params_, grad_;
  nn::Adam<float> adam_;
  // Normalisation: (1 x obs_dim + act_dim) inputs, (1 x obs_dim + 1) outputs.
  nn::Matrix<float> in_mean_, in_std_, out_mean_, out_std_;

  // Scratch.
  TransitionRows segment_;
  nn::Matrix<float> x_, t_, y_;
  MamlParams<float> scratch_params_, scratch_grad_;
};

}  // namespace m3po::agent
