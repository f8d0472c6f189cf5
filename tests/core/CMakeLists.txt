# Core planner tests. Each file is its own executable (the allocation test
# must be: it replaces the global allocator). Labels: every test here has
# "core"; the slow ones also "heavy", so that the qemu-user cross run can
# leave them out with `ctest -LE heavy`.

# Moving AI benchmark data, read at run time. AUVPLAN_MOVINGAI_DIR in the
# environment overrides this; the tests skip when neither exists.
get_filename_component(AUVPLAN_MOVINGAI_DEFAULT_DIR
  ${CMAKE_SOURCE_DIR}/../shared/data/movingai ABSOLUTE)

function(auvplan_core_test_exe name)
  add_executable(${name} ${ARGN} test_panic.cpp)
  target_link_libraries(${name} PRIVATE auvplan::core GTest::gtest_main)
  auvplan_warnings(${name})
endfunction()

function(auvplan_core_test name)
  cmake_parse_arguments(arg "HEAVY" "" "" ${ARGN})
  auvplan_core_test_exe(${name} ${arg_UNPARSED_ARGUMENTS})
  set(labels core)
  if(arg_HEAVY)
    list(APPEND labels heavy)
  endif()
  # POST_BUILD discovery (the default): PRE_TEST breaks on re-configure
  # with CMake 3.25; cross builds run the listing under the emulator.
  gtest_discover_tests(${name}
    TEST_PREFIX "core."
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${labels}")
endfunction()

auvplan_core_test(core_planner_random_test planner_random_test.cpp)
auvplan_core_test(core_free_space_test free_space_test.cpp)
auvplan_core_test(core_indexed_heap_test indexed_heap_test.cpp)
auvplan_core_test(core_capacity_test capacity_test.cpp)
auvplan_core_test(core_bad_input_test bad_input_test.cpp)

# Counts every heap allocation (tests/support/counting_alloc.h replaces the
# global allocator); Eigen's own check is on as well.
auvplan_core_test(core_allocation_test allocation_test.cpp)
target_link_libraries(core_allocation_test PRIVATE auvplan_test_counting_alloc)
target_compile_definitions(core_allocation_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)

# One executable, one CTest test per map, so that only the large maze is heavy.
auvplan_core_test_exe(core_movingai_test movingai_test.cpp)
target_compile_definitions(core_movingai_test PRIVATE
  AUVPLAN_MOVINGAI_DEFAULT_DIR="${AUVPLAN_MOVINGAI_DEFAULT_DIR}")
foreach(map Arena Maze)
  string(TOLOWER ${map} lower)
  add_test(NAME core.movingai.${lower}
    COMMAND core_movingai_test --gtest_filter=MovingAi.${map})
  set_tests_properties(core.movingai.${lower} PROPERTIES
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
set_tests_properties(core.movingai.arena PROPERTIES LABELS core)
set_tests_properties(core.movingai.maze PROPERTIES LABELS "core;heavy")
add_subdirectory(cost)

# Real-time behaviour: replans that used to overflow recover by themselves,
# budgets bound the work per step.
auvplan_core_test(core_replan_recovery_test replan_recovery_test.cpp)
