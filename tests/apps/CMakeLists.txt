m3po_add_test(cli_test SOURCES bounds_command_test.cc LIBS m3po_cli_test_support)
m3po_add_test(plot_cli_test SOURCES plot_command_test.cc LIBS m3po_cli_test_support m3po_plots_test_support)
m3po_add_test(verify_cli_test SOURCES verify_command_test.cc LIBS m3po_cli_test_support)
m3po_add_test(train_cli_test SOURCES train_command_test.cc LIBS m3po_cli_test_support)
m3po_add_test(estimate_cli_test SOURCES estimate_command_test.cc LIBS m3po_cli_test_support)
# The resume soak (docs/reliability.md): SIGKILL a tiny run 10 times, resume, compare.
add_test(NAME ResumeSoak.TenKillsGiveTheUninterruptedProgress
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/resume-soak.sh $<TARGET_FILE:m3po> 10 1)
set_tests_properties(ResumeSoak.TenKillsGiveTheUninterruptedProgress PROPERTIES LABELS slow TIMEOUT 300)
add_subdirectory(sweep)  # apps/sweep
m3po_add_test(actions_cli_test SOURCES actions_test.cc LIBS m3po_cli_test_support)
