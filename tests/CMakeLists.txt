# Unit and integration tests (GoogleTest via CTest). Each area owns a
# subfolder with its own CMakeLists.txt; this file only wires them up.

# Host builds use the system GoogleTest (libgtest-dev). Cross builds, or hosts
# without a packaged build, compile it from the Debian source package so the
# tests can run on the target (under qemu-user via CMAKE_CROSSCOMPILING_EMULATOR).
if(NOT CMAKE_CROSSCOMPILING)
  find_package(GTest QUIET)
endif()
if(NOT GTest_FOUND)
  include(AuvplanGTestFromSource)
endif()
include(GoogleTest)
include(AuvplanTestSuites)  # auvplan_gtest_filter, auvplan_gtest_add

add_subdirectory(support)  # test libraries used by the folders below

foreach(sub core node port_linux vcan tools sim firmware paper install bench fuzz reliability)
  if((sub STREQUAL "tools" OR sub STREQUAL "firmware") AND NOT AUVPLAN_BUILD_TOOLS)
    continue()  # tests of host programs need the programs
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# The portable layers must not reach for the heap, exceptions or stdio.
foreach(lib core node)
  if(TARGET auvplan_${lib})
    add_test(NAME ${lib}_symbols
      COMMAND ${PROJECT_SOURCE_DIR}/tools/checks/check_core_symbols.sh
              $<TARGET_FILE:auvplan_${lib}>)
    set_tests_properties(${lib}_symbols PROPERTIES
      ENVIRONMENT "NM=${CMAKE_NM}" LABELS "static")
  endif()
endforeach()
