# apps: the m3po command line. Thin: parsing and printing only.
add_subdirectory(sweep)  # m3po_sweep: process orchestration of `m3po train` runs
add_library(m3po_cli
  cli.cc
  commands.cc
  bounds_command.cc
  plot_command.cc
)
target_include_directories(m3po_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(m3po_cli PUBLIC m3po_bounds m3po_plots Boost::program_options)

# m3po sweep (apps/sweep/ does the work).
target_sources(m3po_cli PRIVATE sweep_command.cc)
target_link_libraries(m3po_cli PUBLIC m3po_sweep)

# m3po verify (bounds/verifier.h).
target_sources(m3po_cli PRIVATE verify_command.cc)

# m3po env (envs/).
target_sources(m3po_cli PRIVATE env_command.cc)
target_link_libraries(m3po_cli PUBLIC m3po_envs)

# m3po train (agent/trainer.h) and m3po estimate (a saved run's estimates).
target_sources(m3po_cli PRIVATE train_command.cc estimate_command.cc)
target_link_libraries(m3po_cli PUBLIC m3po_agent)

add_executable(m3po m3po.cc)
target_link_libraries(m3po PRIVATE m3po_cli)
