# apps/sweep (m3po_sweep) and `m3po sweep`. The runner is tested against
# sweep_fake_trainer, a stand-in for `m3po train` that trains nothing.
add_executable(sweep_fake_trainer fake_trainer.cc)
target_include_directories(sweep_fake_trainer PRIVATE ${PROJECT_SOURCE_DIR})

set(SWEEP_TEST_DEFS FAKE_TRAINER="$<TARGET_FILE:sweep_fake_trainer>")
foreach(t sweep_file grid run_status local_runner slurm collect)
  m3po_add_test(sweep_${t}_test SOURCES ${t}_test.cc sweep_test_util.cc LIBS m3po_sweep m3po_test_support)
  target_compile_definitions(sweep_${t}_test PRIVATE ${SWEEP_TEST_DEFS})
  add_dependencies(sweep_${t}_test sweep_fake_trainer)
endforeach()
m3po_add_test(sweep_cli_test SOURCES sweep_command_test.cc sweep_test_util.cc LIBS m3po_sweep m3po_cli_test_support)
target_compile_definitions(sweep_cli_test PRIVATE ${SWEEP_TEST_DEFS} M3PO_BINARY_FOR_TESTS="$<TARGET_FILE:m3po>"
                           M3PO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sweep_cli_test sweep_fake_trainer)

# A real single-node Slurm (munged, slurmctld, slurmd on localhost, generated
# slurm.conf) running a two-run sweep to completion. Skips (exit 77) where
# Slurm cannot be installed or started.
add_test(NAME sweep_slurm_cluster
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:m3po> $<TARGET_FILE:sweep_fake_trainer>)
set_tests_properties(sweep_slurm_cluster PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 900)
