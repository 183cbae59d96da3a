# agent/policy: the meta-policy (SAC with a PEARL-style context encoder, or
# plain SAC) and the data-collection policy pi_D fitted by behaviour cloning.
add_library(m3po_agent_policy
  behaviour_cloning.cc
  context_encoder.cc
  gru_context_encoder.cc
  meta_policy.cc
  mppi.cc
  product_context_encoder.cc
  sac.cc
  squashed_gaussian.cc
)
target_include_directories(m3po_agent_policy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(m3po_agent_policy PUBLIC m3po_nn m3po_agent_data OpenMP::OpenMP_CXX)
