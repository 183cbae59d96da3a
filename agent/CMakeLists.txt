# agent: the training loop (Algorithm 2) and its parts, one library per concept,
# dependencies pointing down only:
#   m3po_agent         the trainer floor: settings, k schedules, rollouts, estimates, the loop
#   m3po_agent_model   dynamics models (meta-model, MLP ensemble, oracle) behind RolloutModel
#   m3po_agent_policy  SAC, the meta-policy and its context encoder, pi_D
#   m3po_agent_data    D_env and D_model (EpisodeStore, BranchStore), history windows
#   m3po_nn            layers and Adam on Eigen
add_subdirectory(nn)
add_subdirectory(data)
add_subdirectory(policy)
add_subdirectory(model)

add_library(m3po_agent
  batch_mixer.cc
  branched_rollout.cc
  depth_probe.cc
  k_schedule.cc
  l2a_controller.cc
  estimate_study.cc
  live_estimator.cc
  memory_plan.cc
  model_factory.cc
  policy_age.cc
  policy_evaluation.cc
  progress_log.cc
  run_directory.cc
  saved_run.cc
  trainer.cc
  trainer_checkpoint.cc
  trainer_settings.cc
  trainer_wiring.cc
  update_guard.cc
)
target_include_directories(m3po_agent PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(m3po_agent PUBLIC m3po_agent_model m3po_agent_policy m3po_agent_data OpenMP::OpenMP_CXX)
# The trainer wires in the environments, the estimators and the bounds (bound-guided k).
target_link_libraries(m3po_agent PUBLIC m3po_envs m3po_bounds m3po_estimators)
