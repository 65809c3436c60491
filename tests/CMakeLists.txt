find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per module, in the folder of its layer (tests/<layer>/test_<module>.cpp).
set(POSICAST_UNIT_TESTS rt/mode rt/compat rt/shaper rt/shaper_families rt/shaper_ei rt/shaper_um rt/shaper_si rt/actuator rt/drive_blocks rt/chain_stream rt/stream rt/tracking_stream rt/ramp_shaper_stream rt/multi_stream rt/fixed_streams rt/chain_block rt/phasor
    analysis/piecewise_linear analysis/r_value analysis/closed_form analysis/plant analysis/sweep
    analysis/sensitivity analysis/advise analysis/range_design analysis/box_design analysis/move analysis/sampled_simulation analysis/limits analysis/modal
    io/csv io/export io/export_tracking)
if(POSICAST_BUILD_SIM)
  list(APPEND POSICAST_UNIT_TESTS identify/sinusoid_fit identify/mode_fit identify/forced_fit identify/noise_model identify/drive_fit identify/resonance sim/ode sim/crane sim/hoist)
endif()
foreach(path IN LISTS POSICAST_UNIT_TESTS)
  get_filename_component(name ${path} NAME)
  get_filename_component(dir ${path} DIRECTORY)
  add_executable(test_${name} ${dir}/test_${name}.cpp)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${name} PRIVATE posicast::posicast GTest::gtest_main)
  gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST)
endforeach()
# The exported C header is compiled by the C compiler in the test (a C compiler is enabled with the C interface).
if(CMAKE_C_COMPILER)
  target_compile_definitions(test_export PRIVATE POSICAST_C_COMPILER="${CMAKE_C_COMPILER}")
else()
  target_compile_definitions(test_export PRIVATE POSICAST_C_COMPILER="cc")
endif()

# The real-time core without exceptions: every rt header alone in its own translation unit, and
# every rt source, compiled with -fno-exceptions -fno-rtti and no include path but posicast's.
file(GLOB POSICAST_RT_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/include
     CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/posicast/rt/*.hpp
     ${PROJECT_SOURCE_DIR}/include/posicast/rt/detail/*.hpp)
list(APPEND POSICAST_RT_HEADERS posicast/rt.hpp)
set(_tus "")
foreach(h IN LISTS POSICAST_RT_HEADERS)
  string(MAKE_C_IDENTIFIER ${h} id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/rt_alone/${id}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${h}\"\n#include \"${h}\"  // and include guards\n")
  list(APPEND _tus ${tu})
endforeach()
list(TRANSFORM POSICAST_RT_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE _rt_abs)
add_library(rt_sources_no_exceptions OBJECT ${_rt_abs})
set(_alone rt_sources_no_exceptions)
# The headers alone are a check of the compiler's front end only (nothing of them is linked or run):
# the sanitized build leaves it to this one, and runs test_rt_no_exceptions under the sanitizers.
if(NOT POSICAST_SANITIZE)
  add_library(rt_headers_alone OBJECT ${_tus})
  list(APPEND _alone rt_headers_alone)
endif()
foreach(t IN LISTS _alone)
  set_target_properties(${t} PROPERTIES UNITY_BUILD OFF)  # each alone, even with -DCMAKE_UNITY_BUILD=ON
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_features(${t} PRIVATE cxx_std_20)
  target_compile_options(${t} PRIVATE -fno-exceptions -fno-rtti -Werror)
endforeach()
add_executable(test_rt_no_exceptions rt/test_no_exceptions.cpp $<TARGET_OBJECTS:rt_sources_no_exceptions>)
target_include_directories(test_rt_no_exceptions PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_features(test_rt_no_exceptions PRIVATE cxx_std_20)
target_compile_options(test_rt_no_exceptions PRIVATE -fno-exceptions -fno-rtti)
if(TARGET rt_headers_alone)
  add_dependencies(test_rt_no_exceptions rt_headers_alone)
endif()
add_test(NAME rt_no_exceptions COMMAND test_rt_no_exceptions)

add_subdirectory(c)  # the C interface: tests/c/CMakeLists.txt

if(POSICAST_BUILD_CLI)
  add_executable(test_commands cli/test_commands.cpp)
  target_include_directories(test_commands PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_commands PRIVATE posicast_commands GTest::gtest_main)
  gtest_discover_tests(test_commands DISCOVERY_MODE PRE_TEST)

endif()
if(POSICAST_BUILD_CLI AND POSICAST_BUILD_SIM)  # the whole tool, crane included
  foreach(name IN ITEMS cli hostile identify resonance_cli modal_cli)  # the binary end to end
    add_executable(test_${name} cli/test_${name}.cpp)
    target_link_libraries(test_${name} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
    target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/include)  # rt's header-only tables
    target_compile_definitions(test_${name} PRIVATE POSICAST_EXE="$<TARGET_FILE:posicast_cli>")
    add_dependencies(test_${name} posicast_cli)
    gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST)
  endforeach()

  add_test(NAME demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo.sh $<TARGET_FILE:posicast_cli>
                             ${CMAKE_CURRENT_BINARY_DIR}/demo-out)
  # The demo's figures as figures.py recorded drawing them, against the report's captions: units on
  # the axes, each line named once, the parameters in the caption (scripts/figure_check.py).
  set_tests_properties(demo PROPERTIES FIXTURES_SETUP demo_out)
  add_test(NAME report_figures COMMAND ${PROJECT_SOURCE_DIR}/scripts/figure_check.py ${CMAKE_CURRENT_BINARY_DIR}/demo-out)
  set_tests_properties(report_figures PROPERTIES FIXTURES_REQUIRED demo_out PASS_REGULAR_EXPRESSION "figures: ok")
endif()

if(NOT POSICAST_SANITIZE)
  add_test(NAME installed_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install-test)
  set_tests_properties(installed_package PROPERTIES
    PASS_REGULAR_EXPRESSION "installed package: ok")
endif()

add_test(NAME layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR}
                           ${PROJECT_BINARY_DIR}/posicast-layers.txt)
set_tests_properties(layers PROPERTIES PASS_REGULAR_EXPRESSION "layers: ok")

# No function over 80 lines in src, include, cli and python/src (scripts/function_lengths.py, issue 22), with
# the interpreter python/CMakeLists.txt takes: Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
find_package(Python 3.9 COMPONENTS Interpreter)
if(Python_Interpreter_FOUND)
  add_test(NAME function_lengths
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py --check src include cli
                   python/src
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(function_lengths PROPERTIES PASS_REGULAR_EXPRESSION "function_lengths: ok")
endif()

# The Python package (tests/python: pytest, and the Python examples).
if(TARGET posicast_python)
  add_subdirectory(python)
endif()
