# Tests of the `auvplan` host program: golden runs of the bundled scenarios
# and a table of broken inputs. Both drive the real binary; the golden test
# also links the scenario library to re-check the runs independently.
if(NOT TARGET auvplan)
  return()
endif()

add_executable(tools_cli_test golden_test.cpp bad_input_test.cpp)
target_link_libraries(tools_cli_test PRIVATE auvplan_scenario auvplan_port_linux GTest::gtest_main)
target_compile_definitions(tools_cli_test PRIVATE
  AUVPLAN_CLI="$<TARGET_FILE:auvplan>"
  AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
auvplan_warnings(tools_cli_test)
add_dependencies(tools_cli_test auvplan)

add_test(NAME tools_cli_golden COMMAND tools_cli_test --gtest_filter=CliGolden.*)
add_test(NAME tools_cli_errors COMMAND tools_cli_test --gtest_filter=-CliGolden.*)
set_tests_properties(tools_cli_golden tools_cli_errors PROPERTIES LABELS "tools" TIMEOUT 120)

# issue 6: plot, export, current import, movingai, tune (tests/tools/tools6_test.cpp ...)
include(tools6_tests.cmake)

# Missions: sensor discovery, on_path pop-ups, waypoint targets (the scenario
# library directly; the Moving AI maze from the shared data, skipped without).
get_filename_component(AUVPLAN_MISSIONS_MOVINGAI_DIR
  ${CMAKE_SOURCE_DIR}/../shared/data/movingai ABSOLUTE)
add_executable(tools_missions_test missions_test.cpp)
target_link_libraries(tools_missions_test PRIVATE auvplan_scenario auvplan_port_linux
  GTest::gtest_main)
target_compile_definitions(tools_missions_test PRIVATE
  AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUVPLAN_MOVINGAI_DEFAULT_DIR="${AUVPLAN_MISSIONS_MOVINGAI_DIR}")
auvplan_warnings(tools_missions_test)
add_test(NAME tools_missions COMMAND tools_missions_test)
set_tests_properties(tools_missions PROPERTIES LABELS "tools" TIMEOUT 600)
