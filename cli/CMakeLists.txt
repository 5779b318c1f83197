add_library(dasr_cli_support STATIC dry_run.cc export_command.cc falsify_command.cc fit_command.cc junit.cc list_command.cc params_command.cc
  scenario_json.cc stats_command.cc verdict.cc)
target_include_directories(dasr_cli_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dasr_cli_support PUBLIC dasr::engine dasr::analysis dasr::reports PRIVATE nlohmann_json::nlohmann_json fmt::fmt)

add_executable(dasr main.cc)
target_link_libraries(dasr PRIVATE dasr_cli_support dasr::reports dasr::cluster CLI11::CLI11)
set_target_properties(dasr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
