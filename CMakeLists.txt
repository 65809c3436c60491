cmake_minimum_required(VERSION 3.25)
project(posicast VERSION 0.1.0 LANGUAGES CXX)

# Developer conveniences default on only when posicast is the top-level project.
set(_top OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(_top ON)
endif()
option(POSICAST_BUILD_CLI "Build the posicast command-line tool" ON)
option(POSICAST_BUILD_TESTS "Build the test suite" ${_top})
option(POSICAST_BUILD_EXAMPLES "Build the examples" ${_top})
option(POSICAST_BUILD_BENCH "Build the benchmarks (build/posicast-bench)" ${_top})
option(POSICAST_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

if(POSICAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(posicast
  src/mode.cpp
  src/shaper.cpp
  src/shaper_stream.cpp
  src/piecewise_linear.cpp
  src/static_map.cpp
  src/actuator.cpp
  src/chain_stream.cpp
  src/r_value.cpp
  src/closed_form.cpp
  src/plant.cpp
  src/csv.cpp
  src/predict.cpp
  src/table.cpp
  src/ode.cpp
  src/fit.cpp
  src/crane.cpp
  src/experiment.cpp
  src/sweep.cpp
)
add_library(posicast::posicast ALIAS posicast)
target_include_directories(posicast PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(posicast PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
target_link_libraries(posicast PRIVATE fmt::fmt Eigen3::Eigen)
target_compile_options(posicast PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

if(POSICAST_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  add_executable(posicast_cli
    cli/main.cpp
    cli/options.cpp
    cli/cmd_shaper.cpp
    cli/cmd_predict.cpp
    cli/cmd_stream.cpp
    cli/cmd_experiments.cpp
  )
  set_target_properties(posicast_cli PROPERTIES OUTPUT_NAME posicast
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_libraries(posicast_cli PRIVATE posicast::posicast CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
  target_compile_options(posicast_cli PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endif()

if(POSICAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(POSICAST_BUILD_BENCH AND NOT POSICAST_SANITIZE)
  find_package(benchmark REQUIRED)
  add_executable(posicast_bench bench/bench_main.cpp)
  target_link_libraries(posicast_bench PRIVATE posicast::posicast benchmark::benchmark)
  set_target_properties(posicast_bench PROPERTIES OUTPUT_NAME posicast-bench
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

if(POSICAST_BUILD_EXAMPLES)
  add_executable(example_01_predict_deadzone examples/01_predict_deadzone.cpp)
  target_link_libraries(example_01_predict_deadzone PRIVATE posicast::posicast)
  if(POSICAST_BUILD_TESTS)
    add_test(NAME example_01_predict_deadzone COMMAND example_01_predict_deadzone)
    set_tests_properties(example_01_predict_deadzone PROPERTIES
      PASS_REGULAR_EXPRESSION "with inverse \\(E=0.2\\): \\|R\\| = 0.0485 \\(eq. 26 says 0.0485\\)")
  endif()
endif()

include(GNUInstallDirs)
install(TARGETS posicast EXPORT posicastTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT posicastTargets NAMESPACE posicast:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posicast)
install(FILES cmake/posicastConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/posicast)
