cmake_minimum_required(VERSION 3.20)
project(auvplan VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Bare-metal targets (arm-none-eabi) build only the portable libraries and
# the firmware example; everything with an OS underneath is skipped.
option(AUVPLAN_BARE_METAL "Build only core/node and the bare-metal example" OFF)
option(AUVPLAN_BUILD_TESTS "Build the unit tests" ON)
option(AUVPLAN_BUILD_TOOLS "Build the host tools" ON)
# The measuring programs no test runs (auvplan-core-bench, auvplan-profile-plan,
# auvplan-distance-field-bench, auvplan-node-tick-bench): the sanitizer and
# coverage builds in CI leave them out (auvplan-bench stays: bench_quick).
option(AUVPLAN_BUILD_BENCH "Build the benchmark and profiling programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/tools/cmake)
include(AuvplanWarnings)
include(GNUInstallDirs)

# Eigen is header-only, so the host's copy serves every target (cross builds
# search outside CMAKE_FIND_ROOT_PATH for it); AUVPLAN_EIGEN_INCLUDE_DIR is
# the fallback when no Eigen3Config.cmake exists.
find_package(Eigen3 3.3 QUIET NO_MODULE NO_CMAKE_FIND_ROOT_PATH)
if(NOT TARGET Eigen3::Eigen)
  find_path(AUVPLAN_EIGEN_INCLUDE_DIR Eigen/Core
            PATHS /usr/include/eigen3 /usr/local/include/eigen3
            NO_CMAKE_FIND_ROOT_PATH)
  if(NOT AUVPLAN_EIGEN_INCLUDE_DIR)
    message(FATAL_ERROR "Eigen 3 not found: apt-get install libeigen3-dev")
  endif()
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES ${AUVPLAN_EIGEN_INCLUDE_DIR})
endif()

add_subdirectory(core)
add_subdirectory(hal)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()

if(NOT AUVPLAN_BARE_METAL)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/port_linux/CMakeLists.txt)
    add_subdirectory(port_linux)
  endif()
  if(AUVPLAN_BUILD_TOOLS)
    add_subdirectory(tools)
  elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/node/CMakeLists.txt)
    add_subdirectory(tools/node)  # auvplan-node, node maps only (tools/node/CMakeLists.txt)
  endif()
  if(AUVPLAN_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
else()
  enable_testing()  # firmware_m7_matches_host (qemu-system-arm)
  add_subdirectory(tools/firmware)
endif()

include(AuvplanInstall)
