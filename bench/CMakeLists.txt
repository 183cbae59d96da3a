# Benchmark programs (not timed tests): `make bench` runs them.
add_executable(bounds_bench bounds_bench.cc)
target_link_libraries(bounds_bench PRIVATE m3po_bounds)
add_executable(verifier_bench verifier_bench.cc)
target_link_libraries(verifier_bench PRIVATE m3po_bounds)
add_executable(envs_bench envs_bench.cc)
target_link_libraries(envs_bench PRIVATE m3po_envs)

add_executable(nn_bench nn_bench.cc)
target_link_libraries(nn_bench PRIVATE m3po_nn OpenMP::OpenMP_CXX)
target_compile_definitions(nn_bench PRIVATE M3PO_NN_BENCH_TORCH="${CMAKE_CURRENT_SOURCE_DIR}/nn_bench_torch.py")

add_executable(trainer_bench trainer_bench.cc)
target_link_libraries(trainer_bench PRIVATE m3po_agent)
target_compile_definitions(trainer_bench PRIVATE M3PO_SAC_BENCH_TORCH="${CMAKE_CURRENT_SOURCE_DIR}/sac_bench_torch.py")
# Meta-policy: SAC update, Act and pi_D fit at halfcheetah shapes (docs/agent.md).
add_executable(sac_bench sac_bench.cc)
target_link_libraries(sac_bench PRIVATE m3po_agent)
target_compile_definitions(sac_bench PRIVATE M3PO_SAC_BENCH_TORCH="${CMAKE_CURRENT_SOURCE_DIR}/sac_bench_torch.py")
# L2A: one MPPI action and one MAML meta-gradient at halfcheetah sizes, beside PyTorch (docs/performance.md).
add_executable(l2a_bench l2a_bench.cc)
target_link_libraries(l2a_bench PRIVATE m3po_agent)
target_compile_definitions(l2a_bench PRIVATE M3PO_L2A_BENCH_TORCH="${CMAKE_CURRENT_SOURCE_DIR}/l2a_bench_torch.py")
