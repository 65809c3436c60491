# Fuzz targets (libFuzzer) and the soak test of posicast: a top-level project of its own, built with
# clang in build-fuzz/ (Makefile targets fuzz, fuzz-ci and soak; tests/fuzz/README.md).
#
#   CC=clang CXX=clang++ cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
#
# Everything, the library included, is compiled with AddressSanitizer + UndefinedBehaviorSanitizer
# (no recovery: the first report aborts) and with libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link); the fuzz targets link libFuzzer's main (-fsanitize=fuzzer).
cmake_minimum_required(VERSION 3.25)
project(posicast_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# RelWithDebInfo with line tables only: all that the sanitizers' and libFuzzer's stack traces
# need, and it builds in a third of the time of -g (Eigen and CLI11 carry a lot of debug info).
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -gline-tables-only -DNDEBUG" CACHE STRING "" FORCE)
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -gline-tables-only -DNDEBUG" CACHE STRING "" FORCE)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Directory-wide, so the posicast targets added below get them too.
set(POSICAST_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(${POSICAST_FUZZ_SANITIZE} -fsanitize=fuzzer-no-link)
add_link_options(-fsanitize=address,undefined)
include(${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/warnings.cmake)  # posicast's warnings, here too

# The library and the CLI's subcommands (posicast_app), nothing else: no tests, examples or
# benchmarks. EXCLUDE_FROM_ALL: only what the targets below link is built (not the posicast tool).
set(POSICAST_BUILD_TESTS OFF)
set(POSICAST_BUILD_EXAMPLES OFF)
set(POSICAST_BUILD_BENCH OFF)
set(POSICAST_BUILD_CLI ON)
set(POSICAST_SANITIZE OFF)  # the flags above already
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../.. posicast EXCLUDE_FROM_ALL)

find_package(fmt REQUIRED)  # fuzz_csv prints numbers as CsvWriter does

# posicast::sim (Eigen) is linked by the CLI's commands but never runs here (fuzz_options only
# parses): it is built unoptimized, which takes a fifth of the time.
if(TARGET posicast_sim)
  target_compile_options(posicast_sim PRIVATE -O0 -g0)
endif()

# The SI designers are LP searches (ms per design): with coverage feedback inside it, fuzz_design
# spends its time there (the simplex's every comparison is new coverage) and runs 200 inputs/s.
# Compiled with the sanitizers but without coverage, its refusals and results are still checked.
set(POSICAST_NO_COVERAGE -fno-sanitize-coverage=trace-pc-guard,trace-cmp,indirect-calls,inline-8bit-counters,pc-table)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/../../src/rt/shaper_si.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/../../src/rt/shaper_um_si.cpp
                            DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../..
                            PROPERTIES COMPILE_OPTIONS "${POSICAST_NO_COVERAGE}")

# posicast::identify's fits spend their time in Eigen (J^T J, LDLT, the FFT): no coverage there
# (coverage_ignore_eigen.txt), so that fuzz_identify keeps the coverage of the layer's own code at
# a usable speed. An option of the target (all its sources) rather than of each source: CMake
# leaves a source with options of its own out of the unity batches (POSICAST_UNITY).
if(TARGET posicast_identify)
  target_compile_options(posicast_identify PRIVATE
                         -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignore_eigen.txt)
endif()

set(POSICAST_FUZZ_TARGETS fuzz_csv fuzz_options fuzz_command_rvalue fuzz_streams fuzz_tracking fuzz_design fuzz_limits)
# fuzz_identify needs posicast::identify (Eigen), which -DPOSICAST_BUILD_SIM=OFF leaves out.
if(TARGET posicast_identify)
  list(APPEND POSICAST_FUZZ_TARGETS fuzz_identify)
endif()
foreach(t IN LISTS POSICAST_FUZZ_TARGETS)
  add_executable(${t} ${t}.cpp)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()
target_link_libraries(fuzz_csv PRIVATE posicast::io fmt::fmt)
target_link_libraries(fuzz_options PRIVATE posicast_app)
target_link_libraries(fuzz_command_rvalue PRIVATE posicast::analysis)
target_link_libraries(fuzz_streams PRIVATE posicast::analysis)
target_include_directories(fuzz_streams PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # tests/counting_new.hpp
target_link_libraries(fuzz_tracking PRIVATE posicast::rt)
target_include_directories(fuzz_tracking PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fuzz_design PRIVATE posicast::rt)
target_link_libraries(fuzz_limits PRIVATE posicast::analysis)
target_include_directories(fuzz_limits PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # tests/counting_new.hpp
if(TARGET posicast_identify)
  target_link_libraries(fuzz_identify PRIVATE posicast::identify)
endif()
add_custom_target(fuzz_targets DEPENDS ${POSICAST_FUZZ_TARGETS})

# The soak: 10^9 samples through the real-time chain against the exact path (soak.cpp). Its own
# translation unit carries no coverage instrumentation (it is no fuzz target), only the sanitizers.
add_executable(posicast_soak soak.cpp)
target_compile_options(posicast_soak PRIVATE ${POSICAST_NO_COVERAGE})
target_link_libraries(posicast_soak PRIVATE posicast::analysis)
set_target_properties(posicast_soak PROPERTIES OUTPUT_NAME posicast-soak RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
