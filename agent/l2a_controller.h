// L2A's controller (GrBAL, Nagabandi et al. 2019): at every step, adapt the
// meta-learned dynamics model with one inner gradient step on the last M real
// transitions of the episode (agent/model/maml_model.h), then choose the
// action by MPPI over the adapted model's predicted observations and rewards
// (agent/policy/mppi.h). The trainer meta-trains the model on D_env between
// collection phases; this class only plans and owns the model.
//
// The history window of the current step (agent/data/transition_batch.h, H =
// M) holds the last M steps [o_i | a_i | r_i]; with the current observation
// next to it, it gives the M transitions (o_i, a_i, r_i, o_{i+1}).
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>

#include "agent/data/transition_batch.h"
#include "agent/model/maml_model.h"
#include "agent/policy/mppi.h"

namespace m3po::agent {

struct L2aSettings {
  MamlSettings model;
  MppiSettings mppi;
  void Validate() const {
    model.Validate();
    mppi.Validate();
  }
};

class L2aController {
 public:
  // layout.horizon must equal settings.model.past (the adaptation data).
  L2aController(const L2aSettings& settings, const WindowLayout& layout, const Eigen::VectorXd& action_low,
                const Eigen::VectorXd& action_high, std::uint64_t seed);
  L2aController(const L2aController&) = delete;  // The planner's model callback points at this object.
  L2aController& operator=(const L2aController&) = delete;

  // The action for row `row` of windows (the history before obs): adapts on
  // the window's transitions, plans from obs. nominal: that episode's plan
  // (ResetNominal at its start), updated. Draws only from rng.
  void Act(const HistoryWindows& windows, int row, const Eigen::Ref<const Eigen::VectorXf>& obs,
           Eigen::MatrixXf* nominal, std::mt19937_64& rng, Eigen::VectorXf* action);
  void ResetNominal(Eigen::MatrixXf* nominal) const { mppi_.ResetNominal(nominal); }

  MamlModel& model() { return model_; }
  // The adapted parameters theta' the last Act planned with.
  const MamlParams<float>& adapted() const { return adapted_; }

 private:
  WindowLayout layout_;
  MamlModel model_;
  Mppi mppi_;
  MamlParams<float> adapted_;
  TransitionRows recent_;
  Mppi::Dynamics dynamics_;
};

}  // namespace m3po::agent
