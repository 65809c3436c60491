# A project that uses the *installed* posicast package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(posicast_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(posicast REQUIRED)
add_executable(consumer ${EXAMPLE})
target_link_libraries(consumer PRIVATE posicast::posicast)
