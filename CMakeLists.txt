cmake_minimum_required(VERSION 3.25)
project(posicast VERSION 0.2.0 LANGUAGES CXX)

# The layers (docs/architecture.md), each a target and a folder:
#   posicast::rt        include/posicast/rt, src/rt: per-sample blocks; no dependency, -fno-exceptions ok
#   posicast::analysis  include/posicast/analysis, src/analysis: exact commands, R-values, predict
#   posicast::io        include/posicast/io, src/io: CSV in and out, exports
#   posicast::identify  include/posicast/identify, src/identify: fits of modes and drives to logs
#   posicast::sim       include/posicast/sim, src/sim: ODE, virtual crane, the paper's procedures
#   posicast::posicast  all of them
# Developer conveniences default on only when posicast is the top-level project.
set(_top OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(_top ON)
endif()
option(POSICAST_BUILD_SIM "Build posicast::identify and posicast::sim (identification, the virtual crane; need Eigen)" ON)
option(POSICAST_BUILD_CLI "Build the posicast command-line tool" ON)
option(POSICAST_BUILD_TESTS "Build the test suite" ${_top})
option(POSICAST_BUILD_EXAMPLES "Build the examples" ${_top})
option(POSICAST_BUILD_BENCH "Build the benchmarks (build/posicast-bench)" ${_top})
# The Python package (build/python/posicast; pybind11 and python3-dev from Debian). Not in the
# sanitized build: an ASan module needs the sanitizer preloaded into the interpreter.
set(_python ${_top})
if(POSICAST_SANITIZE)
  set(_python OFF)
endif()
option(POSICAST_BUILD_PYTHON "Build the Python package posicast (needs the CLI)" ${_python})
option(POSICAST_BUILD_C "Build the C interface posicast::c (include/posicast/c/posicast.h)" ON)
option(POSICAST_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# Embedded mode: posicast::rt itself built with -fno-exceptions -fno-rtti, and nothing else.
option(POSICAST_RT_ONLY "Build only posicast::rt, with -fno-exceptions -fno-rtti (firmware)" OFF)
# Unity builds: the libraries above posicast::rt, the CLI's and the Python module's sources compiled
# POSICAST_UNITY_BATCH to a translation unit, so that fmt, nlohmann-json, CLI11 and Eigen are parsed
# once a batch instead of once a source (the build from scratch in about half the CPU time). OFF: one
# translation unit per source, as before (an edit then recompiles its source alone). posicast::rt
# and posicast::c stay one unit per source either way: the real-time code the benchmarks measure is
# compiled as shipped. Within a library, names private to a source (anonymous namespaces) must
# therefore differ from one source to the next; web/CMakeLists.txt batches all of them together.
option(POSICAST_UNITY "Compile the libraries above rt, the CLI and the Python module in unity batches" ON)
set(POSICAST_UNITY_BATCH 8 CACHE STRING "Sources per unity translation unit (POSICAST_UNITY)")
function(posicast_unity)
  set_target_properties(${ARGN} PROPERTIES UNITY_BUILD ${POSICAST_UNITY} UNITY_BUILD_BATCH_SIZE ${POSICAST_UNITY_BATCH})
endfunction()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 20)  # tests, tools, examples; the libraries say it themselves (PUBLIC cxx_std_20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static libraries go into the Python module, so they are position independent then; the
# executables stay as they were (the sample loops of the benchmarks inline there).
set(POSICAST_LIBRARY_PIC OFF)
if(POSICAST_BUILD_PYTHON AND NOT POSICAST_RT_ONLY)
  set(POSICAST_LIBRARY_PIC ON)
endif()

if(POSICAST_SANITIZE)
  # -O1 -g1: line tables are all a sanitizer report needs, and the build takes half the time of
  # -O2 -g (27 s against 50 s for a CLI11 translation unit): CI's budget is the sanitized build.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/warnings.cmake)  # the same warnings for every target of the tree
# Hot loops on 32-byte boundaries: where the linker happens to put them otherwise moves the
# R-value's speed by 11% between builds of the same code (docs/performance.md).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-falign-loops=32 POSICAST_HAS_ALIGN_LOOPS)
set(POSICAST_ALIGN $<$<BOOL:${POSICAST_HAS_ALIGN_LOOPS}>:-falign-loops=32>)
include(GNUInstallDirs)

# The generated config header: version and the parts this build has.
if(POSICAST_BUILD_SIM AND NOT POSICAST_RT_ONLY)
  set(POSICAST_HAS_SIM 1)
else()
  set(POSICAST_HAS_SIM 0)
endif()
configure_file(cmake/config.hpp.in ${PROJECT_BINARY_DIR}/include/posicast/config.hpp @ONLY)

# One library per layer. Sources live in src/<layer>/, headers in include/posicast/<layer>/.
function(posicast_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(posicast_${name} ${L_SOURCES})
  add_library(posicast::${name} ALIAS posicast_${name})
  set_target_properties(posicast_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME posicast-${name}
                        POSITION_INDEPENDENT_CODE ${POSICAST_LIBRARY_PIC})
  target_compile_features(posicast_${name} PUBLIC cxx_std_20)
  target_include_directories(posicast_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(posicast_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  target_compile_options(posicast_${name} PRIVATE ${POSICAST_ALIGN})
  if(NOT name MATCHES "^(rt|c)$")
    posicast_unity(posicast_${name})
  endif()
  # The layer graph is this: the layers below it (its PUBLIC posicast:: links) and the packages
  # it needs privately. posicast_write_layers() writes it out for the checks and the package.
  set(_below "")
  foreach(d IN LISTS L_PUBLIC)
    if(d MATCHES "^posicast::(.+)$")
      list(APPEND _below ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY POSICAST_LAYERS ${name})
  set_property(GLOBAL PROPERTY POSICAST_LAYER_BELOW_${name} ${_below})
  set_property(GLOBAL PROPERTY POSICAST_LAYER_PACKAGES_${name} ${L_PRIVATE})
endfunction()

# The layers under `layer`, transitively, nearest first.
function(posicast_layers_under layer out)
  get_property(_todo GLOBAL PROPERTY POSICAST_LAYER_BELOW_${layer})
  set(_all "")
  while(_todo)
    list(POP_FRONT _todo _l)
    if(NOT _l IN_LIST _all)
      list(APPEND _all ${_l})
      get_property(_next GLOBAL PROPERTY POSICAST_LAYER_BELOW_${_l})
      list(APPEND _todo ${_next})
    endif()
  endwhile()
  set(${out} ${_all} PARENT_SCOPE)
endfunction()

# The one written form of the layer graph: build/posicast-layers.txt, a line "layer: the layers it
# may include" each (tests/check_layers.sh checks the sources and docs/architecture.md against
# it), and POSICAST_CONFIG_LAYERS, the package config's dependencies (cmake/posicastConfig.cmake.in).
function(posicast_write_layers)
  get_property(_layers GLOBAL PROPERTY POSICAST_LAYERS)
  set(_text "")
  set(_config "")
  foreach(l IN LISTS _layers)
    posicast_layers_under(${l} _under)
    get_property(_below GLOBAL PROPERTY POSICAST_LAYER_BELOW_${l})
    list(JOIN _under " " _u)
    list(JOIN _below " " _b)
    string(APPEND _text "${l}: ${_u}\n")
    string(APPEND _text "${l} links: ${_b}\n")
    string(APPEND _config "set(_posicast_under_${l} ${_u})\n")
    get_property(_packages GLOBAL PROPERTY POSICAST_LAYER_PACKAGES_${l})
    set(_finds "")
    if("fmt::fmt" IN_LIST _packages)
      string(APPEND _finds "  find_dependency(fmt)\n")
    endif()
    if("Threads::Threads" IN_LIST _packages)
      string(APPEND _finds "  find_dependency(Threads)\n")
    endif()
    if("Eigen3::Eigen" IN_LIST _packages)
      string(APPEND _finds "  find_dependency(Eigen3 3.3 NO_MODULE)\n")
    endif()
    string(APPEND _config "macro(_posicast_packages_${l})\n${_finds}endmacro()\n")
  endforeach()
  file(WRITE ${PROJECT_BINARY_DIR}/posicast-layers.txt "${_text}")
  set(POSICAST_CONFIG_LAYERS "${_config}" PARENT_SCOPE)
endfunction()

set(POSICAST_RT_SOURCES src/rt/status.cpp src/rt/mode.cpp src/rt/shaper.cpp src/rt/shaper_families.cpp
    src/rt/shaper_ei.cpp src/rt/shaper_si.cpp src/rt/shaper_um_si.cpp src/rt/shaper_stream.cpp src/rt/ramp_shaper_stream.cpp src/rt/tracking_shaper_stream.cpp
    src/rt/actuator.cpp src/rt/chain_stream.cpp src/rt/limiter_chain_stream.cpp src/rt/plant.cpp src/rt/plant_block.cpp src/rt/chain_block.cpp src/rt/multi_stream.cpp src/rt/pipeline_multi.cpp)
posicast_layer(rt SOURCES ${POSICAST_RT_SOURCES})
# No a * b + c fused into one rounding anywhere in rt: the multi-channel clones for AVX-512 (which
# GCC compiles with FMA) must round as the single-channel streams do, bit for bit. C++ leaves
# contraction on by default even in -std=c++20.
target_compile_options(posicast_rt PRIVATE $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-ffp-contract=off>)
if(POSICAST_RT_ONLY)
  target_compile_options(posicast_rt PRIVATE -fno-exceptions -fno-rtti)
  target_compile_definitions(posicast_rt PRIVATE POSICAST_RT_ONLY=1)  # no thread-local design memo
endif()
set(POSICAST_COMPONENTS rt)
if(POSICAST_BUILD_C)  # the C interface over rt (include/posicast/c/posicast.h), in every build; its example is C
  enable_language(C)
  posicast_layer(c SOURCES src/c/posicast_c.cpp PUBLIC posicast::rt)
  # What a program linked by the C compiler needs for the C++ underneath (posicast-c.pc says it too).
  target_link_libraries(posicast_c INTERFACE $<$<LINK_LANGUAGE:C>:stdc++> $<$<LINK_LANGUAGE:C>:m>)
  if(POSICAST_RT_ONLY)
    target_compile_options(posicast_c PRIVATE -fno-exceptions -fno-rtti)
  endif()
  list(APPEND POSICAST_COMPONENTS c)
endif()

if(NOT POSICAST_RT_ONLY)
  find_package(fmt REQUIRED)
  find_package(Threads REQUIRED)  # std::thread: the analysis runs independent cases in parallel
  find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)
  posicast_layer(analysis
    SOURCES src/analysis/check.cpp src/analysis/piecewise_linear.cpp src/analysis/static_map.cpp
            src/analysis/exact_chain.cpp src/analysis/exact_plant.cpp src/analysis/r_value.cpp
            src/analysis/closed_form.cpp src/analysis/predict.cpp src/analysis/shaper_choice.cpp src/analysis/sweep.cpp src/analysis/sweep_families.cpp src/analysis/sweep_move.cpp src/analysis/move.cpp src/analysis/s_curve.cpp src/analysis/smoother.cpp src/analysis/sampled_simulation.cpp src/analysis/scheduled_shaper.cpp src/analysis/scheduled_simulation.cpp
            src/analysis/sensitivity.cpp src/analysis/advise.cpp src/analysis/range_design.cpp src/analysis/box_signal.cpp src/analysis/box_worst.cpp src/analysis/box_design.cpp src/analysis/box_scan.cpp src/analysis/box_levels.cpp src/analysis/box_banded.cpp src/analysis/limits.cpp
            src/analysis/excitation.cpp src/analysis/smoothing.cpp src/analysis/modal.cpp
    PUBLIC posicast::rt PRIVATE fmt::fmt Threads::Threads)
  # As rt: the box search's 4-lane sums round the same on every x86 target and in the browser
  # (with -march flags that enable FMA, GCC would fuse a * b + c, even in -std=c++20).
  target_compile_options(posicast_analysis PRIVATE $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-ffp-contract=off>)
  posicast_layer(io SOURCES src/io/output.cpp src/io/csv.cpp src/io/table_csv.cpp src/io/grid_input.cpp src/io/export.cpp
                  src/io/export_code.cpp src/io/export_firmware.cpp src/io/export_tracking.cpp PUBLIC posicast::analysis PRIVATE fmt::fmt)
  target_include_directories(posicast_io PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
  target_compile_definitions(posicast_io PRIVATE POSICAST_EXPORT_VERSION="${PROJECT_VERSION}")
  list(APPEND POSICAST_COMPONENTS analysis io)
  if(POSICAST_BUILD_SIM)
    find_package(Eigen3 3.3 REQUIRED NO_MODULE)
    posicast_layer(identify
      SOURCES src/identify/damped_modes.cpp src/identify/sinusoid_fit.cpp src/identify/mode_fit.cpp
              src/identify/window.cpp src/identify/drive_fit.cpp src/identify/noise_model.cpp
              src/identify/mode_search.cpp src/identify/forced_modes.cpp src/identify/forced_fit.cpp
              src/identify/welch.cpp src/identify/resonance.cpp src/identify/resonance_shapers.cpp
      PUBLIC posicast::analysis PRIVATE fmt::fmt Eigen3::Eigen)
    posicast_layer(sim
      SOURCES src/sim/ode.cpp src/sim/pendulum.cpp src/sim/crane.cpp src/sim/experiment.cpp
              src/sim/experiment_hoist.cpp src/sim/experiment_machine.cpp src/sim/resonance_test.cpp
      PUBLIC posicast::identify PRIVATE fmt::fmt Eigen3::Eigen)
    list(APPEND POSICAST_COMPONENTS identify sim)
  endif()

  add_library(posicast INTERFACE)
  add_library(posicast::posicast ALIAS posicast)
  target_link_libraries(posicast INTERFACE posicast::rt posicast::analysis posicast::io
                        $<$<BOOL:${POSICAST_BUILD_SIM}>:posicast::identify> $<$<BOOL:${POSICAST_BUILD_SIM}>:posicast::sim>)
endif()

posicast_write_layers()

if(POSICAST_BUILD_CLI AND NOT POSICAST_RT_ONLY)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  add_subdirectory(cli)
endif()

if(POSICAST_BUILD_PYTHON AND POSICAST_BUILD_CLI AND NOT POSICAST_RT_ONLY)
  add_subdirectory(python)
endif()

if(POSICAST_BUILD_TESTS AND NOT POSICAST_RT_ONLY)
  enable_testing()
  add_subdirectory(tests)
endif()

if(POSICAST_BUILD_BENCH AND NOT POSICAST_SANITIZE AND NOT POSICAST_RT_ONLY)
  find_package(benchmark REQUIRED)
  add_executable(posicast_bench bench/bench_main.cpp)
  target_link_libraries(posicast_bench PRIVATE posicast::posicast benchmark::benchmark)
  set_target_properties(posicast_bench PROPERTIES OUTPUT_NAME posicast-bench
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  # The sampled chain's error against the exact analysis (docs/theory.md, "Sampling error").
  add_executable(posicast_sampling_error bench/sampling_error.cpp)
  target_link_libraries(posicast_sampling_error PRIVATE posicast::posicast)
  set_target_properties(posicast_sampling_error PROPERTIES OUTPUT_NAME posicast-sampling-error
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

if(POSICAST_BUILD_EXAMPLES AND NOT POSICAST_RT_ONLY)
  add_subdirectory(examples)
endif()

# Installation: libraries, headers of the built layers, the CLI, CMake package and pkg-config.
include(CMakePackageConfigHelpers)
set(_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/posicast)
foreach(c IN LISTS POSICAST_COMPONENTS)
  install(TARGETS posicast_${c} EXPORT posicast-${c}-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT posicast-${c}-targets NAMESPACE posicast:: DESTINATION ${_cmakedir})
  install(DIRECTORY include/posicast/${c} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/posicast)
endforeach()
install(FILES include/posicast/rt.hpp ${PROJECT_BINARY_DIR}/include/posicast/config.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/posicast)
if(TARGET posicast)
  install(TARGETS posicast EXPORT posicast-umbrella-targets)
  install(EXPORT posicast-umbrella-targets NAMESPACE posicast:: DESTINATION ${_cmakedir})
  install(FILES include/posicast/posicast.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/posicast)
endif()
if(TARGET posicast_cli)
  install(TARGETS posicast_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
configure_package_config_file(cmake/posicastConfig.cmake.in ${PROJECT_BINARY_DIR}/posicastConfig.cmake
                              INSTALL_DESTINATION ${_cmakedir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/posicastConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/posicastConfig.cmake ${PROJECT_BINARY_DIR}/posicastConfigVersion.cmake
        DESTINATION ${_cmakedir})
# pkg-config: posicast-rt (the core alone), posicast (everything built, static libraries) and
# posicast-c (the C interface, with what a C linker needs for the C++ underneath).
file(RELATIVE_PATH POSICAST_PC_UP /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)  # relocatable: prefix from the .pc
set(POSICAST_PC_LIBS "")
foreach(c IN LISTS POSICAST_COMPONENTS)
  string(PREPEND POSICAST_PC_LIBS "-lposicast-${c} ")  # the layers above first, for static linking
endforeach()
foreach(pc IN ITEMS posicast-rt posicast posicast-c)
  if((pc STREQUAL "posicast" AND NOT TARGET posicast) OR (pc STREQUAL "posicast-c" AND NOT TARGET posicast_c))
    continue()
  endif()
  configure_file(cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
