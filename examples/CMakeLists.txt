# Numbered examples: 01 uses the whole library, 02 the real-time core alone, without exceptions,
# 03 its streams of fixed structure.
add_executable(example_01_predict_deadzone 01_predict_deadzone.cpp)
target_link_libraries(example_01_predict_deadzone PRIVATE posicast::posicast)

add_executable(example_02_firmware_loop 02_firmware_loop.cpp)
target_link_libraries(example_02_firmware_loop PRIVATE posicast::rt)
target_compile_options(example_02_firmware_loop PRIVATE -fno-exceptions -fno-rtti)

add_executable(example_03_fixed_structure_loop 03_fixed_structure_loop.cpp)
target_link_libraries(example_03_fixed_structure_loop PRIVATE posicast::rt)
target_compile_options(example_03_fixed_structure_loop PRIVATE -fno-exceptions -fno-rtti)

if(POSICAST_BUILD_TESTS)
  add_test(NAME example_01_predict_deadzone COMMAND example_01_predict_deadzone)
  set_tests_properties(example_01_predict_deadzone PROPERTIES
    PASS_REGULAR_EXPRESSION "with inverse \\(E=0.2\\): \\|R\\| = 0.0485 \\(eq. 26 says 0.0485\\)")
  add_test(NAME example_02_firmware_loop COMMAND example_02_firmware_loop)
  set_tests_properties(example_02_firmware_loop PROPERTIES
    PASS_REGULAR_EXPRESSION "residual sway 0.0485")
  add_test(NAME example_03_fixed_structure_loop COMMAND example_03_fixed_structure_loop)
  set_tests_properties(example_03_fixed_structure_loop PROPERTIES
    PASS_REGULAR_EXPRESSION "residual sway at 4 s 0.0477 .*same bits as ShaperStream -> ChainStream: yes")
endif()

add_subdirectory(c)  # the C interface's examples, in C99
