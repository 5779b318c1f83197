cmake_minimum_required(VERSION 3.25)
project(dasr VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Monte Carlo robustness and verification harness for a dual-arm free-floating space robot")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DASR_BUILD_TESTS "Build the GoogleTest suite and its oracles (MuJoCo, Orocos KDL)" ON)
option(DASR_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(DASR_WERROR "Treat compiler warnings in dasr's own code as errors (CI)" OFF)
set(DASR_SANITIZE "" CACHE STRING "Instrument everything dasr compiles: address (ASan + UBSan) or thread (TSan)")
set_property(CACHE DASR_SANITIZE PROPERTY STRINGS "" address thread)
option(DASR_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DasrHelpers)

# Dependencies: Debian 12 packages only (scripts/install-deps, ../shared/DEPENDENCIES.md).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLiteCpp REQUIRED)
find_package(Ceres REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Pagmo CONFIG REQUIRED)  # the falsification optimisers (CMA-ES, differential evolution)
find_package(mujoco REQUIRED)  # the dynamic plant (engine/plant/dynamic_plant.h)
find_package(urdfdom REQUIRED)  # robots from URDF (engine/robot/urdf_file.h)

# Warnings for dasr's own code only: third-party headers come in through imported targets, whose
# include directories are -isystem.
add_compile_options(-Wall -Wextra -Wpedantic)
if(DASR_WERROR)
  add_compile_options(-Werror)
endif()
include(DasrSanitizers)

# Layers, each linking only those before it: engine <- analysis <- reports <- cli, engine <- cluster <- cli.
add_subdirectory(engine)
add_subdirectory(analysis)
add_subdirectory(reports)
add_subdirectory(cluster)
add_subdirectory(cli)
include(DasrInstall)

if(DASR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  find_package(orocos_kdl REQUIRED)
  find_package(OpenTURNS CONFIG REQUIRED)  # the rare-event estimators' oracle
  add_subdirectory(properties)
  add_subdirectory(tests)
endif()

if(DASR_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(DASR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
