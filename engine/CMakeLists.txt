# dasr::engine — robot model, kinematics and momentum, planners, plant, scenarios, the campaign
# runner. The bottom layer: it links no other dasr target (tests/layers checks its includes).
set(DASR_BUILTIN_FILES
  campaigns/robots/paper.toml
  campaigns/robots/paper.urdf
  campaigns/robots/paper.dasr.toml
  campaigns/scenarios/S1.toml
  campaigns/scenarios/S2.toml
  campaigns/default.toml
  campaigns/paper_singularity.toml
  campaigns/paper_disturbance.toml
  campaigns/model_mismatch.toml
  campaigns/scenarios/crossing.toml
  campaigns/singular_crossings.toml
  campaigns/actuator_lag.toml
  campaigns/sensor_noise.toml
  campaigns/ci_quick.toml
  campaigns/rare_base_hold.toml
  campaigns/servo_limits.toml
  campaigns/servo_limits_S1.toml)
dasr_embed_files(${CMAKE_CURRENT_BINARY_DIR}/builtin_files_data.cc ${PROJECT_SOURCE_DIR} ${DASR_BUILTIN_FILES})

add_library(dasr_engine STATIC
  campaign/campaign.cc
  campaign/coordinator.cc
  campaign/dispersion.cc
  campaign/folder_lock.cc
  campaign/input_space.cc
  campaign/ledger.cc
  campaign/merge_shards.cc
  campaign/metrics.cc
  campaign/parameters.cc
  campaign/run_campaign.cc
  campaign/run_falsify.cc
  campaign/run_subset.cc
  campaign/sampling_design.cc
  campaign/trial.cc
  campaign/trial_queue.cc
  common/builtin_files.cc
  common/counter_rng.cc
  common/markup_escape.cc
  common/toml_reader.cc
  common/write_file.cc
  math/damped_inverse.cc
  math/inertia.cc
  math/mrp.cc
  math/smallest_singular_value.cc
  math/so3.cc
  path/line_slerp_path.cc
  path/pose.cc
  path/singular_crossing.cc
  rare/importance_sampling.cc
  rare/subset_simulation.cc
  planner/planner.cc
  planner/registry.cc
  planner/sdls.cc
  plant/dynamic_plant.cc
  plant/kinematic_plant.cc
  plant/mujoco_model.cc
  plant/plant.cc
  robot/kinematics.cc
  robot/momentum.cc
  robot/robot.cc
  robot/robot_file.cc
  robot/state.cc
  robot/summary.cc
  robot/urdf_export.cc
  robot/urdf_file.cc
  scenario/metrics.cc
  scenario/run_scenario.cc
  scenario/scenario.cc
  scenario/scenario_file.cc
  scenario/decay_window.cc
  scenario/scenario_run.cc
  search/falsification.cc
  stl/formula.cc
  stl/monitor.cc
  scenario/series_csv.cc
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_files_data.cc)
add_library(dasr::engine ALIAS dasr_engine)
# The version, declared once (project() in the top-level CMakeLists.txt), as common/version.h.
configure_file(common/version.h.in ${PROJECT_BINARY_DIR}/include/common/version.h @ONLY)
# Engine headers are included relative to engine/ ("campaign/campaign.h"); installed under
# include/dasr/, so that both "campaign/campaign.h" and <dasr/campaign/campaign.h> work outside.
target_include_directories(dasr_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                              $<INSTALL_INTERFACE:include/dasr> $<INSTALL_INTERFACE:include>)
target_compile_features(dasr_engine PUBLIC cxx_std_20)
target_link_libraries(dasr_engine PUBLIC Eigen3::Eigen
                      PRIVATE tomlplusplus::tomlplusplus fmt::fmt TBB::tbb SQLiteCpp nlohmann_json::nlohmann_json Boost::headers Pagmo::pagmo mujoco::mujoco
                              urdfdom::urdfdom_model)
