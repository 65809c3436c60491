# Installed package: find_package(posicast) gives the target posicast::posicast.
include(CMakeFindDependencyMacro)
find_dependency(fmt)
find_dependency(Eigen3 3.3 NO_MODULE)
include("${CMAKE_CURRENT_LIST_DIR}/posicastTargets.cmake")
