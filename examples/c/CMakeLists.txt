# The C interface's examples, compiled as C99: 01 streams a shaper and a drive (its output must
# equal the C++ API's, tests/c/example_reference.cpp), 02 shows the error codes.
if(NOT TARGET posicast_c)
  return()
endif()
foreach(name IN ITEMS 01_shaper_stream 02_error_codes)
  add_executable(example_c_${name} ${name}.c)
  target_link_libraries(example_c_${name} PRIVATE posicast::c)
  set_target_properties(example_c_${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(example_c_${name} PRIVATE -Werror)  # and posicast's warnings
endforeach()
target_link_libraries(example_c_02_error_codes PRIVATE m)

if(POSICAST_BUILD_TESTS AND TARGET c_example_reference)
  add_test(NAME example_c_01_shaper_stream
           COMMAND ${CMAKE_COMMAND} -DC_PROGRAM=$<TARGET_FILE:example_c_01_shaper_stream>
                   -DCPP_PROGRAM=$<TARGET_FILE:c_example_reference> -P ${PROJECT_SOURCE_DIR}/tests/c/compare_outputs.cmake)
  add_test(NAME example_c_02_error_codes COMMAND example_c_02_error_codes)
  set_tests_properties(example_c_02_error_codes PROPERTIES PASS_REGULAR_EXPRESSION "error codes: ok")
endif()
