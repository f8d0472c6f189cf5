# Cost-model tests: the lattice and plain planners against an independent
# reference (reference_lattice.h), the distance field, the energy model,
# the path metrics, allocation freedom and replan efficiency. One executable,
# cost_test, holds every file except the allocation test (its own: it
# replaces the global allocator); each file is one CTest test "cost.NAME"
# that runs the file's suites (auvplan_gtest_filter). Every test is labelled
# "cost", the slow ones "heavy" as well (the qemu-user cross run leaves those
# out with -LE heavy).
#
#   auvplan_cost_test(NAME FILE... [HEAVY] [FILTER F] [ARGS A...])
#     adds FILE... to cost_test and the CTest test cost.NAME; FILTER replaces
#     the --gtest_filter derived from the files.

add_executable(cost_test cost_test_panic.cpp)
target_link_libraries(cost_test PRIVATE auvplan::core GTest::gtest_main)
auvplan_warnings(cost_test)

function(auvplan_cost_test name)
  cmake_parse_arguments(arg "HEAVY" "FILTER" "ARGS" ${ARGN})
  target_sources(cost_test PRIVATE ${arg_UNPARSED_ARGUMENTS})
  if(arg_FILTER)
    set(filter "${arg_FILTER}")
  else()
    auvplan_gtest_filter(filter ${arg_UNPARSED_ARGUMENTS})
  endif()
  auvplan_gtest_add(cost_test cost.${name} "${filter}" ${arg_ARGS})
  if(arg_HEAVY)
    set_tests_properties(cost.${name} PROPERTIES LABELS "cost;heavy")
  else()
    set_tests_properties(cost.${name} PROPERTIES LABELS "cost")
  endif()
endfunction()

# The full random families are heavy; a smoke slice of them is not.
auvplan_cost_test(cost_lattice_random_test lattice_random_test.cpp HEAVY
  FILTER "CostLatticeRandom.*")
auvplan_gtest_add(cost_test cost.cost_lattice_random_smoke "CostLatticeRandomSmoke.*")
set_tests_properties(cost.cost_lattice_random_smoke PROPERTIES LABELS "cost")
auvplan_gtest_add(cost_test cost.cost_lattice_random_boundary "CostLatticeRandomBoundary.*")
set_tests_properties(cost.cost_lattice_random_boundary PROPERTIES LABELS "cost")
auvplan_gtest_add(cost_test cost.cost_lattice_random_compressed "CostLatticeRandomCompressed.*")
set_tests_properties(cost.cost_lattice_random_compressed PROPERTIES LABELS "cost")
auvplan_cost_test(cost_greedy_test greedy_test.cpp)
auvplan_cost_test(cost_heuristic_bound_test heuristic_bound_test.cpp)
auvplan_cost_test(cost_distance_field_test distance_field_test.cpp)
auvplan_cost_test(cost_distance_field_boundary_test distance_field_boundary_test.cpp)
auvplan_cost_test(cost_energy_test energy_test.cpp)
auvplan_cost_test(cost_metrics_test metrics_test.cpp)
auvplan_cost_test(cost_replan_ratio_test replan_ratio_test.cpp HEAVY)
auvplan_cost_test(cost_regression_test regression_test.cpp)
auvplan_cost_test(cost_discovery_random_test discovery_random_test.cpp)

# Replaces the global allocator (tests/support/counting_alloc.h): its own
# executable. Eigen's check is on too.
add_executable(cost_alloc_test cost_alloc_test.cpp cost_test_panic.cpp)
target_link_libraries(cost_alloc_test PRIVATE auvplan::core GTest::gtest_main
                                              auvplan_test_counting_alloc)
target_compile_definitions(cost_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
auvplan_warnings(cost_alloc_test)
add_test(NAME cost.cost_alloc_test COMMAND cost_alloc_test)
set_tests_properties(cost.cost_alloc_test PROPERTIES LABELS "cost;heavy")

# The exactness lemma behind the distance field's correction table, and the
# adversarial maps behind it (its own main: --full, --print-table).
add_executable(cost_distance_field_lemma_test distance_field_lemma_test.cpp cost_test_panic.cpp)
target_link_libraries(cost_distance_field_lemma_test PRIVATE auvplan::core GTest::gtest)
auvplan_warnings(cost_distance_field_lemma_test)
add_test(NAME cost.cost_distance_field_lemma_test COMMAND cost_distance_field_lemma_test)
set_tests_properties(cost.cost_distance_field_lemma_test PROPERTIES LABELS "cost")
# The full 3D recomputation (`cost_distance_field_lemma_test --full
# --gtest_filter=*Table3D*`, about 130 s at -O3, 270 s under ASan) is run by
# hand when the table or the lemma changes, not by the test command.
auvplan_cost_test(cost_inputs_test cost_inputs_test.cpp)
auvplan_cost_test(cost_uniform_current_change_test uniform_current_change_test.cpp)
