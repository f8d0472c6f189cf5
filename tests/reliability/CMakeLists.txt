# Reliability tests (docs/reliability.md): fault injection into the node,
# bad input across the layers, and the soak test.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()

# Both count allocations with tests/support/counting_alloc.h.
add_executable(test_node_faults node_faults_test.cpp ../node/test_panic.cpp)
target_link_libraries(test_node_faults PRIVATE auvplan_node auvplan_test_counting_alloc
                                               GTest::gtest_main)
auvplan_warnings(test_node_faults)
add_test(NAME reliability_node_faults COMMAND test_node_faults)
set_tests_properties(reliability_node_faults PROPERTIES LABELS "reliability")

# Soak: one million ticks by default (AUVPLAN_SOAK_TICKS to change the CTest
# run; the binary takes --ticks N --seed S).
set(AUVPLAN_SOAK_TICKS 1000000 CACHE STRING "ticks of the reliability_soak test")
add_executable(test_soak soak_test.cpp ../node/test_panic.cpp)
target_link_libraries(test_soak PRIVATE auvplan_node auvplan_test_counting_alloc)
auvplan_warnings(test_soak)
foreach(seed 1 2 3)
  add_test(NAME reliability_soak_${seed} COMMAND test_soak --ticks ${AUVPLAN_SOAK_TICKS} --seed ${seed})
  set_tests_properties(reliability_soak_${seed} PROPERTIES LABELS "reliability;soak" TIMEOUT 600)
endforeach()

# Bad input across core and the scenario loader (tools: needs auvplan_scenario).
if(TARGET auvplan_scenario)
  add_executable(test_bad_input bad_input_test.cpp ../core/test_panic.cpp)
  target_link_libraries(test_bad_input PRIVATE auvplan_scenario auvplan_core GTest::gtest_main)
  auvplan_warnings(test_bad_input)
  add_test(NAME reliability_bad_input COMMAND test_bad_input --gtest_filter=-*HugeFiles*)
  set_tests_properties(reliability_bad_input PROPERTIES LABELS "reliability" TIMEOUT 300)
  # 10 MB of obstacle entries (about 9 s: yaml-cpp reads ~1.2 MB/s of them)
  # and 50 MB of one unterminated string (about 2 s)
  add_test(NAME reliability_huge_scenario COMMAND test_bad_input --gtest_filter=*HugeFiles*)
  set_tests_properties(reliability_huge_scenario PROPERTIES LABELS "reliability;heavy" TIMEOUT 600)
endif()
