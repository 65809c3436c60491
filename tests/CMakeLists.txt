find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per library module, mirroring src/.
set(POSICAST_UNIT_TESTS mode shaper piecewise_linear actuator chain_stream r_value closed_form plant stream csv
    ode fit crane sweep)
foreach(name IN LISTS POSICAST_UNIT_TESTS)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE posicast::posicast GTest::gtest_main)
  gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST)
endforeach()

if(POSICAST_BUILD_CLI)
  find_package(nlohmann_json REQUIRED)
  add_executable(test_cli test_cli.cpp)
  target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli PRIVATE POSICAST_EXE="$<TARGET_FILE:posicast_cli>")
  add_dependencies(test_cli posicast_cli)
  gtest_discover_tests(test_cli DISCOVERY_MODE PRE_TEST)
endif()

if(POSICAST_BUILD_CLI)
  add_test(NAME demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo.sh $<TARGET_FILE:posicast_cli>
                             ${CMAKE_CURRENT_BINARY_DIR}/demo-out)
endif()

if(NOT POSICAST_SANITIZE)
  add_test(NAME installed_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install-test)
  set_tests_properties(installed_package PROPERTIES
    PASS_REGULAR_EXPRESSION "with inverse \\\\(E=0.2\\\\): \\\\|R\\\\| = 0.0485")
endif()
