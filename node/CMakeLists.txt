# Portable node: CAN codec (tables generated from tools/can/auvplan.dbc) and
# the planner task (node_core.h compiled once, planner_node.h the adapter). Same flags as core: no
# exceptions, no RTTI, no heap, no stdio.
add_library(auvplan_node STATIC
  src/can_codec.cpp
  src/node_core.cpp
  src/planner_node.cpp
  src/node_map.cpp)
add_library(auvplan::node ALIAS auvplan_node)
target_include_directories(auvplan_node PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(auvplan_node PUBLIC auvplan_hal auvplan_core)
target_compile_features(auvplan_node PUBLIC cxx_std_17)
auvplan_warnings(auvplan_node)
auvplan_embedded_flags(auvplan_node)
install(TARGETS auvplan_node EXPORT auvplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
