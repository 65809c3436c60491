# The C interface (posicast::c): its unit tests, and the C++ twin of examples/c/01_shaper_stream.c
# whose output that example must equal byte for byte (the test is in examples/c/CMakeLists.txt).
if(NOT TARGET posicast_c)
  return()
endif()
add_executable(test_c_api test_c_api.cpp)
target_include_directories(test_c_api PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_c_api PRIVATE posicast::c posicast::rt GTest::gtest_main)
gtest_discover_tests(test_c_api TEST_PREFIX "c_api." DISCOVERY_MODE PRE_TEST)

add_executable(c_example_reference example_reference.cpp)
target_include_directories(c_example_reference PRIVATE ${PROJECT_SOURCE_DIR}/examples/c)
target_link_libraries(c_example_reference PRIVATE posicast::rt)
