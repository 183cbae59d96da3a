# agent/model: the dynamics models p_theta (the meta-model of section 6, the MLP
# ensemble of M2PO and MBPO, the oracle and its split with a learned model) behind RolloutModel.
add_library(m3po_agent_model
  dynamics_ensemble.cc
  dynamics_member.cc
  ensemble_rollout_model.cc
  maml_model.cc
  maml_network.cc
  meta_model.cc
  mlp_ensemble.cc
  oracle_model.cc
  split_oracle_model.cc
)
target_include_directories(m3po_agent_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(m3po_agent_model PUBLIC m3po_nn m3po_agent_data m3po_envs OpenMP::OpenMP_CXX)
