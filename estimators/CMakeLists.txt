# estimators: eps_m, eps_pi, eps_m', the slope, eps_r and per-depth model error
# from plain matrices. Depends on Eigen only (docs/estimators.md).
add_library(m3po_estimators
  action_cells.cc
  depth_error.cc
  ensemble_error.cc
  gaussian.cc
  model_error.cc
  policy_shift.cc
  uniform_policy.cc
  reward_error.cc
  slope.cc
  summary.cc
  tracker.cc
)
target_include_directories(m3po_estimators PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(m3po_estimators PUBLIC Eigen3::Eigen)
