add_executable(dasr_bench campaign_bench.cc kinematics_bench.cc scenario_bench.cc)
target_link_libraries(dasr_bench PRIVATE dasr::engine benchmark::benchmark benchmark::benchmark_main)
set_target_properties(dasr_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
