# dasr_add_test(<name> SOURCES <files...> [DEPS <targets...>])
# One GoogleTest executable whose tests ctest discovers one by one.
function(dasr_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "DASR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# dasr_embed_text(<out_cc> <symbol> <input_file>)
# Writes a translation unit defining `extern const std::string_view <symbol>` holding the file's bytes,
# so that the shipped default files are in the binary and `dasr` runs from any directory.
function(dasr_embed_text out_cc symbol input)
  file(READ ${input} content HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," content "${content}")
  file(WRITE ${out_cc}.tmp
       "// Generated from ${input} by cmake/DasrHelpers.cmake; do not edit.\n"
       "#include <string_view>\nnamespace dasr::embedded {\n"
       "static const char k${symbol}[] = {${content} '\\0'};\n"
       "extern const std::string_view ${symbol}(k${symbol}, sizeof(k${symbol}) - 1);\n}\n")
  file(COPY_FILE ${out_cc}.tmp ${out_cc} ONLY_IF_DIFFERENT)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${input})
endfunction()
