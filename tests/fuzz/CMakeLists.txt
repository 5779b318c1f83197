# libFuzzer targets for dasr's file readers (the fuzz preset: clang 14; cmake/DasrSanitizers.cmake
# instruments everything with -fsanitize=fuzzer-no-link,address,undefined). Each target feeds its
# input to one reader and lets only dasr::InputError pass: a crash, a sanitizer report, a leak, a
# hang or any other exception is a finding. tests/fuzz/run runs them (CI: 60 s each).
function(dasr_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE dasr::engine tomlplusplus::tomlplusplus)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

dasr_add_fuzzer(fuzz_robot_file)
dasr_add_fuzzer(fuzz_scenario_file)
dasr_add_fuzzer(fuzz_campaign_file)
dasr_add_fuzzer(fuzz_requirement)
dasr_add_fuzzer(fuzz_urdf_file)
