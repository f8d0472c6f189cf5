# CAN codec tests. The DBC is read at run time from the source tree.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
find_package(Python3 COMPONENTS Interpreter)

set(AUVPLAN_DBC_FILE ${CMAKE_CURRENT_SOURCE_DIR}/../../tools/can/auvplan.dbc)
get_filename_component(AUVPLAN_DBC_FILE ${AUVPLAN_DBC_FILE} ABSOLUTE)
get_filename_component(_auvplan_root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# One executable, node_test, for the GoogleTest files; each file is one
# CTest test NAME running the file's suites (auvplan_gtest_filter).
#   auvplan_node_test(NAME FILE...)
add_executable(node_test test_panic.cpp)
target_link_libraries(node_test PRIVATE auvplan_node GTest::gtest_main)
target_compile_definitions(node_test PRIVATE AUVPLAN_DBC_FILE="${AUVPLAN_DBC_FILE}")
auvplan_warnings(node_test)

function(auvplan_node_test name)
  target_sources(node_test PRIVATE ${ARGN})
  auvplan_gtest_filter(filter ${ARGN})
  auvplan_gtest_add(node_test ${name} "${filter}")
endfunction()

auvplan_node_test(test_can_codec can_codec_test.cpp)
auvplan_node_test(test_can_dbc can_dbc_test.cpp)

# Prints example frames in candump -L format (docs, canmatrix check).
add_executable(can_example_frames can_example_frames.cpp test_panic.cpp)
target_link_libraries(can_example_frames PRIVATE auvplan_node)
auvplan_warnings(can_example_frames)

if(Python3_Interpreter_FOUND)
  add_test(NAME can_dbc_header_up_to_date
    COMMAND ${Python3_EXECUTABLE} ${_auvplan_root}/tools/can/dbc_to_header.py --check
            ${AUVPLAN_DBC_FILE} ${_auvplan_root}/node/include/auvplan/node/can_dbc.h)
endif()

# Second opinion from canmatrix (Debian: python3-canmatrix). The interpreter
# that has it may not be the first python3 on PATH; skipped (77) without it.
set(_canmatrix_python "")
foreach(_py ${Python3_EXECUTABLE} /usr/bin/python3)
  if(_py AND NOT _canmatrix_python)
    execute_process(COMMAND ${_py} -c "import canmatrix.formats"
      RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(_canmatrix_python ${_py})
    endif()
  endif()
endforeach()
if(NOT _canmatrix_python)
  set(_canmatrix_python ${Python3_EXECUTABLE})
endif()
# Host only: the script runs the helper directly (no emulator prefix).
if(_canmatrix_python AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME can_dbc_canmatrix
    COMMAND ${_canmatrix_python} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_canmatrix_check.py
            ${AUVPLAN_DBC_FILE} $<TARGET_FILE:can_example_frames>)
  set_tests_properties(can_dbc_canmatrix PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Planner task (planner_node.h) through FakeCanBus / FakeClock.
auvplan_node_test(test_planner_node planner_node_test.cpp)
# Real-time regressions (slots, sliced clear, current dead-band, RX stamps).
auvplan_node_test(test_node_realtime node_realtime_test.cpp)
# Node maps (node_map.h): round trips, blocked runs, CRC, every bad input.
auvplan_node_test(test_node_map node_map_test.cpp)
# VehiclePositionLocal / GoalLocal: local metres -> cells with NodeConfig::geo.
auvplan_node_test(test_node_local node_local_test.cpp)

# No allocation after start-up (tests/support/counting_alloc.h; own main()).
add_executable(test_node_alloc node_alloc_test.cpp test_panic.cpp)
target_link_libraries(test_node_alloc PRIVATE auvplan_node auvplan_test_counting_alloc)
auvplan_warnings(test_node_alloc)
add_test(NAME test_node_alloc COMMAND test_node_alloc)

# auvplan-node --plan-once on the committed node maps in maps/ (exported
# from the scenarios that tools_node_map lists, which also checks they are
# current): the output line (cost as a hex float, path length and hash) must
# be maps/NAME.plan exactly, on the host and, cross-built, under qemu-user
# (node_aarch64_plan_once.*): the same plans, bit for bit.
if(TARGET auvplan-node)
  if(CMAKE_CROSSCOMPILING)
    set(_plan_once node_${CMAKE_SYSTEM_PROCESSOR}_plan_once)
  else()
    set(_plan_once node_plan_once)
  endif()
  foreach(map example_2d vortex_2d paper_3d_current map3d_dynamic node_e2e node_faults)
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/maps/${map}.plan _expected)
    string(STRIP "${_expected}" _expected)
    string(REGEX REPLACE "([][+.*()^$?|\\\\])" "\\\\\\1" _expected "${_expected}")
    add_test(NAME ${_plan_once}.${map}
      COMMAND auvplan-node --node-map ${CMAKE_CURRENT_SOURCE_DIR}/maps/${map}.avnm --plan-once)
    set_tests_properties(${_plan_once}.${map} PROPERTIES
      PASS_REGULAR_EXPRESSION "^${_expected}\n$" TIMEOUT 60)
  endforeach()
endif()
