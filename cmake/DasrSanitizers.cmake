# Sanitizer and fuzzer instrumentation of everything dasr compiles (the CMakePresets asan, tsan and
# fuzz set the variables). Debian's own libraries (oneTBB, SQLite, toml++, Open MPI) stay
# uninstrumented: ASan still sees their heap through its malloc, TSan does not see their
# synchronisation (tests/sanitize/tsan.supp).
#
# DASR_SANITIZED is defined for the code, so that tests which run whole campaigns choose their
# short variants (support/program.h): under the sanitizers a trial is about 30 times slower.
if(DASR_SANITIZE STREQUAL "address")
  set(DASR_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
elseif(DASR_SANITIZE STREQUAL "thread")
  set(DASR_SANITIZER_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
elseif(NOT DASR_SANITIZE STREQUAL "")
  message(FATAL_ERROR "DASR_SANITIZE must be empty, address or thread (got '${DASR_SANITIZE}')")
endif()

if(DASR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DASR_BUILD_FUZZERS needs clang (libFuzzer): use the fuzz preset")
  endif()
  if(NOT DASR_SANITIZE STREQUAL "")
    message(FATAL_ERROR "DASR_BUILD_FUZZERS brings its own sanitizers; leave DASR_SANITIZE empty")
  endif()
  # The libraries get the coverage instrumentation; only the fuzz targets link libFuzzer's main.
  set(DASR_SANITIZER_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
endif()

if(DASR_SANITIZER_FLAGS)
  add_compile_options(${DASR_SANITIZER_FLAGS})
  add_link_options(${DASR_SANITIZER_FLAGS})
  add_compile_definitions(DASR_SANITIZED=1)
endif()

# Eigen turns off its "glibc malloc is already 16-byte aligned" path when it sees
# __SANITIZE_ADDRESS__ and then frees through its own handmade_aligned_free, which reads the byte in
# front of the block. Debian's Ceres is a static library compiled without the sanitizer, so its copies
# of Eigen's inline allocators use plain malloc/free; the linker keeps one copy of each inline
# function, and a block allocated by one flavour and freed by the other is a heap-buffer-overflow
# (seen in ~Scenario through the dasr program, which links Ceres). One flavour everywhere: glibc's.
if(DASR_SANITIZE STREQUAL "address" OR DASR_BUILD_FUZZERS)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
