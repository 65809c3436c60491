# posicast in the browser (docs/explorer.md): the library and the CLI's subcommands compiled with
# Debian's emscripten into one JavaScript file with the WebAssembly inlined (build-wasm/posicast.js),
# whose C ABI (posicast_wasm.cpp) runs a subcommand in-process and returns its JSON.
# Configured by `make explorer` with emcmake, as a project of its own: the packages' headers come
# from an include folder of their own (the build's deps/), not /usr/include, whose C library headers
# would shadow emscripten's.
cmake_minimum_required(VERSION 3.25)
get_filename_component(POSICAST_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
# posicast's version, as its own CMakeLists.txt says it.
file(STRINGS ${POSICAST_ROOT}/CMakeLists.txt _project REGEX "^project\\(posicast VERSION")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" _version "${_project}")
project(posicast_wasm VERSION ${_version} LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
include(${POSICAST_ROOT}/cmake/warnings.cmake)

set(POSICAST_HAS_SIM 1)
configure_file(${POSICAST_ROOT}/cmake/config.hpp.in ${PROJECT_BINARY_DIR}/include/posicast/config.hpp @ONLY)

# The header-only packages posicast uses, each linked from Debian's /usr/include.
set(_deps ${PROJECT_BINARY_DIR}/deps)
file(MAKE_DIRECTORY ${_deps})
foreach(pkg fmt fast_float CLI nlohmann eigen3/Eigen eigen3/unsupported)
  get_filename_component(_name ${pkg} NAME)
  file(CREATE_LINK /usr/include/${pkg} ${_deps}/${_name} SYMBOLIC)
endforeach()

# Every source of the layers and the CLI but its main(); the lists are the folders.
set(_sources "")
foreach(dir src/rt src/analysis src/io src/identify src/sim cli/commands cli)
  file(GLOB _found CONFIGURE_DEPENDS ${POSICAST_ROOT}/${dir}/*.cpp)
  list(APPEND _sources ${_found})
endforeach()
list(REMOVE_ITEM _sources ${POSICAST_ROOT}/cli/main.cpp)

add_executable(posicast_wasm posicast_wasm.cpp ${_sources})
set_target_properties(posicast_wasm PROPERTIES OUTPUT_NAME posicast SUFFIX .js)
target_include_directories(posicast_wasm PRIVATE ${POSICAST_ROOT}/include ${PROJECT_BINARY_DIR}/include
                          
                           ${POSICAST_ROOT}/cli)
target_include_directories(posicast_wasm SYSTEM PRIVATE ${_deps})
# -ffp-contract=off as the native build: the page's numbers equal the CLI's to the last bit where
# the operations are the same. -msimd128: WebAssembly's 128-bit SIMD (in every current browser),
# for the 4-lane vector code (rt/detail/phasor.hpp, the box search's sums), which clang would
# otherwise lower to scalar code with lane shuffles: the design view's module time 52 -> 18 ms
# (`make explorer-bench`, load 3.5).
target_compile_options(posicast_wasm PRIVATE -fexceptions -ffp-contract=off -msimd128)
# (export.cpp's version is a definition of the target, not of that source: CMake compiles a source
# with definitions of its own alone, outside the unity batches.)
target_compile_definitions(posicast_wasm PRIVATE FMT_HEADER_ONLY POSICAST_EXPORT_VERSION="${PROJECT_VERSION}")
# Unity batches (as the native build's POSICAST_UNITY, here across the layers: one target): the
# module from scratch in about half the CPU time; -DPOSICAST_UNITY=OFF compiles each source alone.
option(POSICAST_UNITY "Compile the module's sources in unity batches" ON)
set(POSICAST_UNITY_BATCH 8 CACHE STRING "Sources per unity translation unit (POSICAST_UNITY)")
set_target_properties(posicast_wasm PROPERTIES UNITY_BUILD ${POSICAST_UNITY} UNITY_BUILD_BATCH_SIZE ${POSICAST_UNITY_BATCH})
target_link_options(posicast_wasm PRIVATE -fexceptions -sSINGLE_FILE=1 -sMODULARIZE=1 -sEXPORT_NAME=createPosicast
  -sALLOW_MEMORY_GROWTH=1 -sFORCE_FILESYSTEM=1 -sENVIRONMENT=web,node
  -sEXPORTED_FUNCTIONS=_posicast_run,_posicast_options -sEXPORTED_RUNTIME_METHODS=ccall,FS)
