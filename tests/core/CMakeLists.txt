# Core planner tests. One executable, core_test, holds every test file here
# except the allocation test (it replaces the global allocator, so it is its
# own executable); CTest sees one test per GoogleTest test, "core.Suite.Name".
# Labels: every test here has "core"; the slow ones also "heavy", so that the
# qemu-user cross run can leave them out with `ctest -LE heavy`.
#
#   auvplan_core_test(NAME FILE... [HEAVY])   adds FILE... to core_test
#     (NAME is only a label for the reader); HEAVY labels its suites "core-heavy" (see below).

# Moving AI benchmark data, read at run time. AUVPLAN_MOVINGAI_DIR in the
# environment overrides this; the tests skip when neither exists.
get_filename_component(AUVPLAN_MOVINGAI_DEFAULT_DIR
  ${CMAKE_SOURCE_DIR}/../shared/data/movingai ABSOLUTE)

function(auvplan_core_test_exe name)
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/test_panic.cpp)
  target_link_libraries(${name} PRIVATE auvplan::core GTest::gtest_main)
  auvplan_warnings(${name})
endfunction()

auvplan_core_test_exe(core_test)
target_compile_definitions(core_test PRIVATE
  AUVPLAN_MOVINGAI_DEFAULT_DIR="${AUVPLAN_MOVINGAI_DEFAULT_DIR}")
set_property(DIRECTORY PROPERTY AUVPLAN_CORE_HEAVY_FILTER "")

function(auvplan_core_test name)
  cmake_parse_arguments(arg "HEAVY" "" "" ${ARGN})
  target_sources(core_test PRIVATE ${arg_UNPARSED_ARGUMENTS})
  if(arg_HEAVY)
    auvplan_gtest_filter(filter ${arg_UNPARSED_ARGUMENTS})
    set_property(DIRECTORY ${CMAKE_CURRENT_FUNCTION_LIST_DIR} APPEND_STRING
      PROPERTY AUVPLAN_CORE_HEAVY_FILTER ":${filter}")
  endif()
endfunction()

# Runs at the end of this directory, once every file is in core_test.
# POST_BUILD discovery (the default): PRE_TEST breaks on re-configure with
# CMake 3.25; cross builds run the listing under the emulator. The Moving AI
# tests are added below, one CTest test per map.
function(auvplan_core_discover)
  get_property(heavy DIRECTORY PROPERTY AUVPLAN_CORE_HEAVY_FILTER)
  gtest_discover_tests(core_test TEST_PREFIX "core." DISCOVERY_TIMEOUT 60
    TEST_FILTER "-MovingAi.*${heavy}" PROPERTIES LABELS "core")
  if(heavy)
    string(SUBSTRING "${heavy}" 1 -1 heavy)
    # One label: gtest_discover_tests flattens a list value ("core;heavy"
    # became the label "core" and a stray word). -L and -LE take regular
    # expressions, so "core-heavy" is selected by -L core and left out by
    # -LE heavy.
    gtest_discover_tests(core_test TEST_PREFIX "core." DISCOVERY_TIMEOUT 60
      TEST_FILTER "${heavy}" PROPERTIES LABELS "core-heavy")
  endif()
endfunction()
cmake_language(DEFER CALL auvplan_core_discover)

auvplan_core_test(core_planner_random_test planner_random_test.cpp)
# Path extraction with suffix reuse against the same planner without it.
auvplan_core_test(core_path_reuse_test path_reuse_test.cpp)
auvplan_core_test(core_free_space_test free_space_test.cpp)
# Compressed lattice storage against the dense one, and a pool too small.
auvplan_core_test(core_lattice_storage_test lattice_storage_test.cpp)
auvplan_core_test(core_indexed_heap_test indexed_heap_test.cpp)
auvplan_core_test(core_bucket_queue_test bucket_queue_test.cpp)
auvplan_core_test(core_unordered_queue_test unordered_queue_test.cpp)
auvplan_core_test(core_capacity_test capacity_test.cpp)
auvplan_core_test(core_bad_input_test bad_input_test.cpp)

# Counts every heap allocation (tests/support/counting_alloc.h replaces the
# global allocator); Eigen's own check is on as well. Its own executable.
auvplan_core_test_exe(core_allocation_test allocation_test.cpp)
target_link_libraries(core_allocation_test PRIVATE auvplan_test_counting_alloc)
target_compile_definitions(core_allocation_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
gtest_discover_tests(core_allocation_test TEST_PREFIX "core." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "core")

# One CTest test per map, so that only the large maze is heavy.
target_sources(core_test PRIVATE movingai_test.cpp)
foreach(map Arena Maze)
  string(TOLOWER ${map} lower)
  add_test(NAME core.movingai.${lower}
    COMMAND core_test --gtest_filter=MovingAi.${map})
  set_tests_properties(core.movingai.${lower} PROPERTIES
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
set_tests_properties(core.movingai.arena PROPERTIES LABELS core)
set_tests_properties(core.movingai.maze PROPERTIES LABELS "core;heavy")

# The replan bound (<= 2 expansions per vertex touched) and the restart of a
# repair that outgrows a fresh plan: the Moving AI maze cases skip loudly
# without the data; seeded mazes and maps need none.
# (core_test has AUVPLAN_MOVINGAI_DEFAULT_DIR.)
auvplan_core_test(core_replan_maze_test replan_maze_test.cpp)
add_subdirectory(cost)

# Line-of-sight waypoints against a brute-force segment/cell reference.
auvplan_core_test(core_waypoints_test waypoints_test.cpp)
# Real-time behaviour: replans that used to overflow recover by themselves,
# budgets bound the work per step.
auvplan_core_test(core_replan_recovery_test replan_recovery_test.cpp)
auvplan_core_test(core_heuristic_weight_test heuristic_weight_test.cpp)
auvplan_core_test(core_sizing_test sizing_test.cpp)
# Random maps against Dijkstra and measured queue peaks: 2.5 s and 6 s on
# the host, several times that under qemu-user, so heavy.
auvplan_core_test(core_heuristic_weight_random_test heuristic_weight_random_test.cpp HEAVY)
auvplan_core_test(core_sizing_random_test sizing_random_test.cpp HEAVY)
