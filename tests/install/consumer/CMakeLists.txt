# An outside project built against an installed dasr (tests/install/run_install_test.cmake):
#   cmake -S tests/install/consumer -B build/consumer -DCMAKE_PREFIX_PATH=P && cmake --build build/consumer
cmake_minimum_required(VERSION 3.25)
project(dasr_consumer LANGUAGES CXX)

find_package(dasr 0.2 REQUIRED)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE dasr::engine dasr::analysis)
