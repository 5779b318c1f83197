# An outside project that tests its own controller with dasr (README "Testing your own controller").
#   cmake -S examples/custom_planner -B build/custom_planner -DCMAKE_PREFIX_PATH=<dasr install prefix>
#   cmake --build build/custom_planner
#   build/custom_planner/my_dasr scenario examples/custom_planner/scenario.toml
cmake_minimum_required(VERSION 3.25)
project(custom_planner LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)  # a controller runs 1000 times a simulated second
endif()

find_package(dasr 0.2 REQUIRED)

# my_dasr is the whole dasr command line with one more planner, "resolved_rate".
add_executable(my_dasr main.cc resolved_rate.cc)
target_link_libraries(my_dasr PRIVATE dasr::cli)
