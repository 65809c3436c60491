# Projects that use the *installed* posicast package, as a user's would.
#  - consumer: example 01 against the umbrella posicast::posicast (find_package(posicast 0.2)).
#  - firmware: example 02 against posicast::rt alone, built with -fno-exceptions -fno-rtti, with
#    fmt and Eigen made unfindable: the rt component must need neither.
#  - C_EXAMPLE: a C program against posicast::c alone, linked by the C compiler, fmt unfindable.
cmake_minimum_required(VERSION 3.25)
project(posicast_consumer CXX)

if(FIRMWARE)
  set(CMAKE_DISABLE_FIND_PACKAGE_fmt ON)
  set(CMAKE_DISABLE_FIND_PACKAGE_Eigen3 ON)
  find_package(posicast 0.2 REQUIRED COMPONENTS rt)
  if(TARGET fmt::fmt OR TARGET Eigen3::Eigen OR TARGET posicast::analysis)
    message(FATAL_ERROR "find_package(posicast COMPONENTS rt) loaded more than the real-time core")
  endif()
  get_target_property(_deps posicast::rt INTERFACE_LINK_LIBRARIES)
  if(_deps)
    message(FATAL_ERROR "posicast::rt has link dependencies: ${_deps}")
  endif()
  add_executable(consumer ${EXAMPLE})
  target_link_libraries(consumer PRIVATE posicast::rt)
  target_compile_options(consumer PRIVATE -fno-exceptions -fno-rtti)
elseif(C_EXAMPLE)
  enable_language(C)
  set(CMAKE_DISABLE_FIND_PACKAGE_fmt ON)
  find_package(posicast 0.2 REQUIRED COMPONENTS c)
  add_executable(consumer ${EXAMPLE})
  target_link_libraries(consumer PRIVATE posicast::c)
  set_target_properties(consumer PROPERTIES LINKER_LANGUAGE C C_STANDARD 99 C_EXTENSIONS OFF)
else()
  find_package(posicast 0.2 REQUIRED)
  add_executable(consumer ${EXAMPLE})
  target_link_libraries(consumer PRIVATE posicast::posicast)
endif()
