# auvplan-node: the planner node on SocketCAN (port_linux), configured from
# a scenario file (auvplan_scenario, tools/cli) or a node map (node_map.h).
# Without the host tools (AUVPLAN_BUILD_TOOLS=OFF, e.g. the aarch64 build)
# it reads node maps only and needs nothing beyond core, node and the port.
# auvplan-node-tick-bench: PlannerNode::tick() times under full traffic
# (figures in docs/node.md; not built with AUVPLAN_BUILD_BENCH=OFF).
if(AUVPLAN_BUILD_TOOLS AND AUVPLAN_BUILD_BENCH)
  add_executable(auvplan-node-tick-bench node_tick_bench.cpp)
  # auvplan::panic comes from the Linux port.
  target_link_libraries(auvplan-node-tick-bench PRIVATE auvplan_node auvplan_port_linux)
  auvplan_warnings(auvplan-node-tick-bench)
endif()

add_executable(auvplan-node main.cpp)
target_link_libraries(auvplan-node PRIVATE auvplan_node auvplan_port_linux)
if(TARGET auvplan_scenario)
  target_link_libraries(auvplan-node PRIVATE auvplan_scenario)
  target_compile_definitions(auvplan-node PRIVATE AUVPLAN_NODE_SCENARIO=1)
else()
  message(STATUS "auvplan_scenario (tools/cli) not available: auvplan-node reads node maps only")
  target_compile_definitions(auvplan-node PRIVATE AUVPLAN_NODE_SCENARIO=0)
endif()
# A cross-built node is linked statically, so that it runs under qemu-user
# (tests/vcan: qemu-aarch64-static in the x86-64 VM) and on a vehicle
# computer without a matching sysroot.
option(AUVPLAN_NODE_STATIC "Link auvplan-node statically" ${CMAKE_CROSSCOMPILING})
if(AUVPLAN_NODE_STATIC)
  target_link_options(auvplan-node PRIVATE -static)
endif()
auvplan_warnings(auvplan-node)
install(TARGETS auvplan-node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
