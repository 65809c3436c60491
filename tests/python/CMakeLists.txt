# The Python package's tests (python3-pytest) and examples, against the built package in
# build/python and the CLI binary beside it.
set(_env "PYTHONPATH=${POSICAST_PYTHON_DIR}" "POSICAST_CLI=$<TARGET_FILE:posicast_cli>" "MPLBACKEND=Agg"
         "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME python_tests
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${_env}" PASS_REGULAR_EXPRESSION "[0-9]+ passed"
                     FAIL_REGULAR_EXPRESSION "failed|error")

# The examples of examples/python, each writing its figure into the build tree.
set(_examples_out ${CMAKE_CURRENT_BINARY_DIR}/examples)
file(MAKE_DIRECTORY ${_examples_out})
foreach(pair IN ITEMS "01_sensitivity_plot|si +duration [0-9.]+ s, V <= 5 % for w/w_design in \\[0.700, 1.300\\]"
                      "02_predict_sweep|largest difference [0-9.]+e-1[5-9]"
                      "03_shape_logged_command|shaped \\+ inverse 0.0[0-9]+"
                      "04_identify_then_shape|with an inverse: residual .R./H 0.00"
                      "05_printer_resonance|recommended: [a-z0-9_]+ at [0-9.]+ Hz"
                      "06_identify_moving_crane|rope [0-9.]+ m .true 6.0 m., off by 0[.][0-9]+ %")
  string(REPLACE "|" ";" parts "${pair}")
  list(GET parts 0 name)
  list(GET parts 1 expect)
  add_test(NAME example_python_${name}
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${name}.py ${_examples_out})
  set_tests_properties(example_python_${name} PROPERTIES ENVIRONMENT "${_env}" PASS_REGULAR_EXPRESSION "${expect}")
endforeach()
