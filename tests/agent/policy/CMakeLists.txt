# agent/policy: squash, context encoder, policy, SAC, behaviour cloning of pi_D.
m3po_add_test(meta_policy_test
  SOURCES squashed_gaussian_test.cc gru_context_encoder_test.cc product_context_encoder_test.cc meta_policy_test.cc sac_test.cc
          behaviour_cloning_test.cc run_pair_test.cc mppi_test.cc
  LIBS m3po_agent_policy m3po_envs)
# SAC learning on toy problems: ~3 s in Release, ~60 s under the sanitizers.
m3po_add_test(sac_learning_test
  SOURCES sac_learning_test.cc
  LIBS m3po_agent_policy
  LABELS slow)
