# bench_main.cc replaces benchmark_main: after the runs it prints dasr's S1 loop over the MuJoCo anchor.
add_executable(dasr_bench bench_main.cc campaign_bench.cc damped_inverse_bench.cc kinematics_bench.cc mpi_bench.cc
               mujoco_anchor_bench.cc scenario_bench.cc servo_stability_bench.cc subset_bench.cc)
target_link_libraries(dasr_bench PRIVATE dasr::engine mujoco::mujoco benchmark::benchmark)
target_compile_definitions(dasr_bench PRIVATE DASR_BINARY="$<TARGET_FILE:dasr>" DASR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(dasr_bench dasr)
set_target_properties(dasr_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
