# The simulated vehicle (tools/sim) against the real node in one process.
if(NOT TARGET auvplan_sim_vehicle)
  return()
endif()
add_executable(sim_test sim_mission_test.cpp)
target_link_libraries(sim_test PRIVATE auvplan_sim_vehicle auvplan_node auvplan_port_linux
                                       GTest::gtest_main)
target_compile_definitions(sim_test PRIVATE AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
auvplan_warnings(sim_test)
add_test(NAME sim_mission COMMAND sim_test)
set_tests_properties(sim_mission PROPERTIES LABELS "tools" TIMEOUT 120)
