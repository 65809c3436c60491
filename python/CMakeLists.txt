# The Python package posicast: the compiled module _core (pybind11, from Debian's pybind11-dev)
# and the pure-Python half in python/posicast/, put together in build/python/posicast/ so that
# PYTHONPATH=build/python /usr/bin/python3 -c "import posicast" works after the build.
# The interpreter is Debian's (/usr/bin/python3) unless Python_EXECUTABLE says otherwise: the
# first python3 on PATH may be another one, without numpy.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(POSICAST_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
# NO_EXTRAS: no LTO (a minute of serial linking on 2 cores for nothing measurable here)
pybind11_add_module(posicast_python MODULE NO_EXTRAS src/module.cpp src/analysis.cpp src/moves.cpp src/commands.cpp src/streams.cpp src/arrays.cpp src/resonance.cpp)
set_target_properties(posicast_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${POSICAST_PYTHON_DIR}/posicast)
target_link_libraries(posicast_python PRIVATE posicast_app fmt::fmt)
posicast_unity(posicast_python)

# The pure-Python files, copied beside the module at build time (edits are picked up).
set(_py_files __init__.py _options.py _results.py _core.pyi py.typed)
set(_py_out)
foreach(f IN LISTS _py_files)
  add_custom_command(OUTPUT ${POSICAST_PYTHON_DIR}/posicast/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/posicast/${f} ${POSICAST_PYTHON_DIR}/posicast/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/posicast/${f})
  list(APPEND _py_out ${POSICAST_PYTHON_DIR}/posicast/${f})
endforeach()
add_custom_target(posicast_python_files ALL DEPENDS ${_py_out})
add_dependencies(posicast_python posicast_python_files)

# cmake --install: into the interpreter's site directory under the prefix (Debian: dist-packages;
# /usr/lib/python3/dist-packages for the prefix /usr, /usr/local/lib/python3.X/dist-packages else).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_site lib/python3/dist-packages)
else()
  set(_site lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(POSICAST_PYTHON_INSTALL_DIR ${_site} CACHE STRING "where cmake --install puts the posicast package, under the prefix")
install(TARGETS posicast_python LIBRARY DESTINATION ${POSICAST_PYTHON_INSTALL_DIR}/posicast)
foreach(f IN LISTS _py_files)
  install(FILES posicast/${f} DESTINATION ${POSICAST_PYTHON_INSTALL_DIR}/posicast)
endforeach()
