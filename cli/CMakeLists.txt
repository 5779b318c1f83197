add_library(dasr_cli_support STATIC dry_run.cc export_command.cc falsify_command.cc fit_command.cc junit.cc list_command.cc params_command.cc
  scenario_json.cc stats_command.cc verdict.cc)
target_include_directories(dasr_cli_support PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/dasr>)
target_link_libraries(dasr_cli_support PUBLIC dasr::engine dasr::analysis dasr::reports PRIVATE nlohmann_json::nlohmann_json fmt::fmt)

# dasr::cli — the whole command line as dasr::Main (cli/main.h), for programs that register their
# own planners; the dasr program is main.cc over it.
add_library(dasr_cli STATIC program.cc)
target_link_libraries(dasr_cli PUBLIC dasr_cli_support dasr::reports dasr::cluster PRIVATE CLI11::CLI11)
add_library(dasr::cli ALIAS dasr_cli)

add_executable(dasr main.cc)
target_link_libraries(dasr PRIVATE dasr::cli)
set_target_properties(dasr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
