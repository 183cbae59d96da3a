// Trainer settings with networks small enough for unit tests on point-mass;
// each test sets its own seed, budget and evaluation cadence on top.
#pragma once

#include <string>

#include "agent/trainer_settings.h"

namespace m3po::agent::testing {

inline TrainerSettings TinyPointMass(const std::string& algo) {
  TrainerSettings s;
  s.env = "point-mass";
  s.algo = algo;
  s.batch_size = 16;
  s.policy_hidden = {16};
  s.encoder_hidden = 4;
  s.encoder_product_hidden = {8};
  s.latent_size = 2;
  s.history_length = 4;
  s.policy_updates_per_step = 1;
  s.rollouts_per_step = 2;
  s.model_hidden = {16};
  s.model_gru_hidden = 3;
  s.ensemble_size = 2;
  s.elites = 1;
  s.model_batch_size = 32;
  s.model_max_epochs = 3;
  s.threads = 1;
  s.l2a.model.hidden = {16};
  s.l2a.model.meta_batch_size = 4;
  s.l2a.model.past = 8;
  s.l2a.model.future = 8;
  s.l2a.model.max_epochs = 3;
  s.l2a.mppi.samples = 32;
  s.l2a.mppi.horizon = 5;
  return s;
}

}  // namespace m3po::agent::testing
