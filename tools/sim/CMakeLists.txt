# auvplan-sim: a simulated vehicle for auvplan-node on SocketCAN (docs/sim.md).
# The vehicle model (sim_vehicle.cpp) has no CAN I/O, for tests.
if(NOT TARGET auvplan_scenario)
  message(STATUS "auvplan_scenario (tools/cli) not available: auvplan-sim is not built")
  return()
endif()
add_library(auvplan_sim_vehicle STATIC sim_vehicle.cpp)
target_include_directories(auvplan_sim_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auvplan_sim_vehicle PUBLIC auvplan_node auvplan_scenario)
auvplan_warnings(auvplan_sim_vehicle)

add_executable(auvplan-sim main.cpp)
# auvplan::panic (codec asserts) comes from the Linux port, linked after the node.
target_link_libraries(auvplan-sim PRIVATE auvplan_sim_vehicle auvplan_node auvplan_port_linux)
auvplan_warnings(auvplan-sim)
install(TARGETS auvplan-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
