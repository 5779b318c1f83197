# dasr::engine — the robot model, kinematics and momentum (later: planners, plant, scenarios, campaigns).
dasr_embed_text(${CMAKE_CURRENT_BINARY_DIR}/paper_robot_toml.cc paper_robot_toml
                ${PROJECT_SOURCE_DIR}/campaigns/robots/paper.toml)

add_library(dasr_engine STATIC
  common/toml_reader.cc
  math/so3.cc
  robot/robot.cc
  robot/state.cc
  robot/kinematics.cc
  robot/momentum.cc
  robot/robot_file.cc
  robot/summary.cc
  ${CMAKE_CURRENT_BINARY_DIR}/paper_robot_toml.cc)
add_library(dasr::engine ALIAS dasr_engine)
target_include_directories(dasr_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dasr_engine PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
