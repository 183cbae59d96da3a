m3po_add_test(estimators_test
  SOURCES gaussian_test.cc summary_test.cc policy_shift_test.cc model_error_test.cc slope_test.cc
    reward_error_test.cc depth_error_test.cc tracker_test.cc
    ensemble_error_test.cc uniform_policy_test.cc action_cells_test.cc
  LIBS m3po_estimators)
