# agent tests, one folder per agent library: the network core in nn/, the
# stores in data/, the models in model/, the policies in policy/, then the
# trainer floor's own files here.
add_subdirectory(nn)
add_subdirectory(data)
add_subdirectory(model)
add_subdirectory(policy)

m3po_add_test(trainer_parts_test
  SOURCES k_schedule_test.cc progress_log_test.cc trainer_settings_test.cc branched_rollout_test.cc memory_plan_test.cc
          depth_probe_test.cc update_guard_test.cc estimate_study_test.cc
  LIBS m3po_agent m3po_test_support)

m3po_add_test(trainer_test SOURCES trainer_test.cc LIBS m3po_agent)
m3po_add_test(l2a_controller_test SOURCES l2a_controller_test.cc LIBS m3po_agent)
m3po_add_test(trainer_estimates_test SOURCES trainer_estimates_test.cc LIBS m3po_agent)
m3po_add_test(policy_age_test SOURCES policy_age_test.cc LIBS m3po_agent m3po_test_support)
m3po_add_test(trainer_termination_test SOURCES trainer_termination_test.cc LIBS m3po_agent)
m3po_add_test(trainer_end_to_end_test SOURCES trainer_end_to_end_test.cc LIBS m3po_agent LABELS slow)
