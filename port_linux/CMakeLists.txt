# Linux port of the hal: SocketCAN, CLOCK_MONOTONIC, stderr log, panic,
# and a poll-based event loop. Hosts and aarch64 vehicle computers only.
add_library(auvplan_port_linux STATIC
  src/boot_epoch.cpp
  src/event_loop.cpp
  src/monotonic_clock.cpp
  src/panic.cpp
  src/socket_can_bus.cpp
  src/status.cpp
  src/stderr_log.cpp)
add_library(auvplan::port_linux ALIAS auvplan_port_linux)
target_include_directories(auvplan_port_linux PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(auvplan_port_linux PUBLIC auvplan_hal)
target_compile_features(auvplan_port_linux PUBLIC cxx_std_17)
auvplan_warnings(auvplan_port_linux)
install(TARGETS auvplan_port_linux EXPORT auvplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Proves the port on a real or virtual CAN interface (tests/vcan runs it
# inside QEMU). Not installed.
add_executable(auvplan-can-selftest examples/can_echo_check.cpp)
target_link_libraries(auvplan-can-selftest PRIVATE auvplan_port_linux)
auvplan_warnings(auvplan-can-selftest)
