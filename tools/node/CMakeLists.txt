# auvplan-node: the planner node on SocketCAN (port_linux), configured from
# a scenario file (auvplan_scenario, tools/cli). auvplan-node-tick-bench:
# PlannerNode::tick() times under full traffic (figures in docs/node.md).
if(AUVPLAN_BUILD_BENCH)
  add_executable(auvplan-node-tick-bench node_tick_bench.cpp)
  # auvplan::panic comes from the Linux port.
  target_link_libraries(auvplan-node-tick-bench PRIVATE auvplan_node auvplan_port_linux)
  auvplan_warnings(auvplan-node-tick-bench)
endif()

if(NOT TARGET auvplan_scenario)
  message(STATUS "auvplan_scenario (tools/cli) not available: auvplan-node is not built")
  return()
endif()
add_executable(auvplan-node main.cpp)
target_link_libraries(auvplan-node PRIVATE auvplan_node auvplan_port_linux auvplan_scenario)
auvplan_warnings(auvplan-node)
install(TARGETS auvplan-node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
