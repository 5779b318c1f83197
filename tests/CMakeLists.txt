include(GoogleTest)

# Test fixtures and independent oracles (finite differences, MuJoCo, Orocos KDL).
add_library(dasr_test_support STATIC
  support/random_state.cc
  support/finite_difference.cc
  support/kdl_chain.cc)
target_include_directories(dasr_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(dasr_test_support PUBLIC dasr::engine mujoco::mujoco ${orocos_kdl_LIBRARIES} PRIVATE fmt::fmt)

dasr_add_test(kinematics_test SOURCES engine/kinematics_test.cc DEPS dasr_test_support)
dasr_add_test(robot_file_test SOURCES engine/robot_file_test.cc DEPS dasr_test_support)
dasr_add_test(urdf_file_test SOURCES engine/urdf_file_test.cc DEPS dasr_test_support fmt::fmt)
dasr_add_test(mujoco_oracle_test SOURCES engine/mujoco_oracle_test.cc DEPS dasr_test_support mujoco::mujoco)
dasr_add_test(kdl_oracle_test SOURCES engine/kdl_oracle_test.cc DEPS dasr_test_support)
dasr_add_test(allocation_test SOURCES engine/allocation_test.cc DEPS dasr::engine)
dasr_add_test(scenario_test SOURCES engine/scenario_test.cc DEPS dasr::engine)
dasr_add_test(scenario_file_test SOURCES engine/scenario_file_test.cc DEPS dasr_test_support)
dasr_add_test(planner_test SOURCES engine/planner_test.cc DEPS dasr::engine)
dasr_add_test(plant_test SOURCES engine/plant_test.cc DEPS dasr::engine)
dasr_add_test(dynamic_plant_test SOURCES engine/dynamic_plant_test.cc DEPS dasr_test_support)
dasr_add_test(mrp_test SOURCES engine/mrp_test.cc DEPS dasr::engine)
dasr_add_test(damped_inverse_test SOURCES engine/damped_inverse_test.cc DEPS dasr::engine)
dasr_add_test(path_test SOURCES engine/path_test.cc DEPS dasr::engine)
dasr_add_test(decay_window_test SOURCES engine/decay_window_test.cc DEPS dasr::analysis dasr::engine)
dasr_add_test(singular_crossing_test SOURCES engine/singular_crossing_test.cc DEPS dasr::engine)
dasr_add_test(dispersion_test SOURCES campaign/dispersion_test.cc DEPS dasr::engine)
dasr_add_test(sampling_design_test SOURCES campaign/sampling_design_test.cc DEPS dasr::engine Boost::headers)
dasr_add_test(parameters_test SOURCES campaign/parameters_test.cc DEPS dasr::engine)
dasr_add_test(trial_queue_test SOURCES campaign/trial_queue_test.cc DEPS dasr_test_support dasr::analysis)
dasr_add_test(campaign_test SOURCES campaign/campaign_test.cc DEPS dasr_test_support dasr::analysis SQLiteCpp)
dasr_add_test(margin_test SOURCES campaign/margin_test.cc DEPS dasr_test_support dasr::analysis SQLiteCpp nlohmann_json::nlohmann_json)
dasr_add_test(requirement_over_time_test SOURCES campaign/requirement_over_time_test.cc DEPS dasr_test_support dasr::analysis dasr::reports SQLiteCpp nlohmann_json::nlohmann_json)
dasr_add_test(falsify_campaign_test SOURCES campaign/falsify_campaign_test.cc DEPS dasr::engine SQLiteCpp PROGRAM)
dasr_add_test(verdict_file_test SOURCES campaign/verdict_file_test.cc DEPS dasr_test_support dasr::analysis)
dasr_add_test(plugin_planner_test SOURCES campaign/plugin_planner_test.cc DEPS dasr::analysis dasr::engine nlohmann_json::nlohmann_json)
dasr_add_test(properties_test SOURCES properties/properties_test.cc DEPS dasr::properties rapidcheck_gtest LABEL properties)
dasr_add_test(stl_test SOURCES stl/stl_test.cc DEPS dasr::engine rapidcheck_gtest)
dasr_add_test(falsification_test SOURCES search/falsification_test.cc DEPS dasr::engine Pagmo::pagmo)
dasr_add_test(statistics_test SOURCES analysis/statistics_test.cc DEPS dasr::analysis)
add_library(dasr_limit_states STATIC rare/analytic_limit_states.cc)
target_include_directories(dasr_limit_states PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dasr_limit_states PUBLIC dasr::engine PRIVATE fmt::fmt)
dasr_add_test(subset_simulation_test SOURCES rare/subset_simulation_test.cc DEPS dasr::engine dasr_limit_states fmt::fmt)
dasr_add_test(subset_oracle_test SOURCES rare/subset_oracle_test.cc DEPS dasr::engine dasr_limit_states OT NO_LEAK_CHECK)
dasr_add_test(subset_campaign_test SOURCES campaign/subset_campaign_test.cc DEPS dasr::engine SQLiteCpp PROGRAM)
dasr_add_test(sobol_indices_test SOURCES analysis/sobol_indices_test.cc DEPS dasr::analysis dasr_test_support OT NO_LEAK_CHECK PROGRAM)
dasr_add_test(importance_sampling_test SOURCES rare/importance_sampling_test.cc DEPS dasr::engine dasr_limit_states)
dasr_add_test(sequential_test SOURCES analysis/sequential_test.cc DEPS dasr::analysis)
dasr_add_test(linear_fit_test SOURCES analysis/linear_fit_test.cc DEPS dasr::analysis)
dasr_add_test(rate_fit_test SOURCES analysis/rate_fit_test.cc DEPS dasr::analysis dasr::engine)
dasr_add_test(rate_windows_test SOURCES analysis/rate_windows_test.cc DEPS dasr_test_support dasr::analysis)
dasr_add_test(cli_test SOURCES cli/cli_test.cc DEPS nlohmann_json::nlohmann_json SQLiteCpp SLOW PROGRAM)
dasr_add_test(misuse_test SOURCES cli/misuse_test.cc DEPS SQLiteCpp SLOW PROGRAM)
dasr_add_test(verdict_test SOURCES cli/verdict_test.cc DEPS nlohmann_json::nlohmann_json fmt::fmt SLOW PROGRAM)
# dasr list, params, stats/fit --json, export --output - and --wide; Python's json and csv read the output.
dasr_add_test(commands_test SOURCES cli/commands_test.cc DEPS fmt::fmt SLOW PROGRAM)

dasr_add_test(report_data_test SOURCES reports/report_data_test.cc DEPS dasr::reports)
target_include_directories(report_data_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
dasr_add_test(report_test SOURCES reports/report_test.cc DEPS dasr::reports SLOW PROGRAM)
dasr_add_test(report_numbers_test SOURCES reports/report_numbers_test.cc DEPS dasr::reports)
dasr_add_test(report_failures_test SOURCES reports/report_failures_test.cc DEPS dasr::reports SLOW PROGRAM)
dasr_add_test(gnuplot_test SOURCES reports/gnuplot_test.cc DEPS dasr::reports)

dasr_add_test(mpi_test SOURCES cluster/mpi_test.cc DEPS dasr::engine LABEL tsan NO_LEAK_CHECK SLOW PROGRAM)
dasr_add_test(wire_test SOURCES cluster/wire_test.cc DEPS dasr::cluster)

# The layers (README "Layout"): each folder includes and links only the folders below it.
function(dasr_add_layer_check folder target)
  set(links ${CMAKE_CURRENT_BINARY_DIR}/layers/${folder}_links.txt)
  file(GENERATE OUTPUT ${links} CONTENT "$<TARGET_PROPERTY:${target},LINK_LIBRARIES>")
  add_test(NAME layers.${folder}
           COMMAND ${CMAKE_COMMAND} -DFOLDER=${PROJECT_SOURCE_DIR}/${folder} "-DFORBIDDEN=${ARGN}" -DLINKS=${links}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
endfunction()
dasr_add_layer_check(engine dasr_engine analysis reports cluster cli properties)
dasr_add_layer_check(analysis dasr_analysis reports cluster cli properties)
dasr_add_layer_check(reports dasr_reports cluster cli properties)
dasr_add_layer_check(cluster dasr_cluster analysis reports cli properties)
dasr_add_layer_check(properties dasr_properties analysis reports cluster cli)
# The check has teeth: an engine header that includes analysis/ is rejected.
add_test(NAME layers.check_rejects_an_upward_include
         COMMAND ${CMAKE_COMMAND} -DFOLDER=${CMAKE_CURRENT_SOURCE_DIR}/layers/violation/engine
                 "-DFORBIDDEN=analysis;reports;cluster;cli" -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
set_tests_properties(layers.check_rejects_an_upward_include
                     PROPERTIES PASS_REGULAR_EXPRESSION "reaches_up[.]h: #include .analysis/statistics[.]h.")

# The install (README "Using dasr as a library", "Testing your own controller"): into a fresh
# prefix, `dasr --version`, an outside project that finds the package, links dasr::engine and
# dasr::analysis, builds and runs, and examples/custom_planner built on dasr::cli and run.
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/custom_planner
                 -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 900)
# dasr's own shared state between std::threads, where ThreadSanitizer sees it (tests/sanitize/tsan.supp).
dasr_add_test(shared_state_test SOURCES sanitize/shared_state_test.cc DEPS dasr::analysis dasr::engine TBB::tbb LABEL tsan)
target_include_directories(shared_state_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
