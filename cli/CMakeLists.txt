add_executable(dasr main.cc)
target_link_libraries(dasr PRIVATE dasr::engine CLI11::CLI11)
set_target_properties(dasr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
