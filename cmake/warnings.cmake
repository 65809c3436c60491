# The warnings every target of posicast is compiled with (the libraries, CLI, Python module, tests,
# benchmarks, examples, fuzz targets): one list, included by CMakeLists.txt and tests/fuzz.
set(POSICAST_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:${POSICAST_WARNINGS}>")
