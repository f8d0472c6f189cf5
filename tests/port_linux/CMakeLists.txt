# port_linux tests that run on any Linux host, with or without SocketCAN.
# The SocketCAN data path itself is exercised by tests/vcan (under QEMU).
add_executable(port_linux_test
  boot_epoch_test.cpp
  event_loop_test.cpp
  periodic_runner_test.cpp
  monotonic_clock_test.cpp
  panic_test.cpp
  socket_can_bus_test.cpp
  socket_can_pair_test.cpp
  status_names_test.cpp
  stderr_log_test.cpp)
target_link_libraries(port_linux_test PRIVATE auvplan_port_linux GTest::gtest_main)
auvplan_warnings(port_linux_test)
if(CMAKE_CXX_FLAGS MATCHES "--coverage")  # tools/checks/run_coverage.sh
  target_compile_definitions(port_linux_test PRIVATE AUVPLAN_COVERAGE=1)
endif()
# Default POST_BUILD discovery: CMake 3.25's PRE_TEST mode leaves a
# self-including file behind after a re-configure (single-config generators).
gtest_discover_tests(port_linux_test
  TEST_PREFIX "port_linux."
  PROPERTIES LABELS "port_linux")

# SocketCanBus::open() against interposed socket/setsockopt/bind (its own
# program: the interposition covers every call in the executable).
add_executable(port_linux_open_test socket_can_open_test.cpp)
target_link_libraries(port_linux_open_test PRIVATE auvplan_port_linux GTest::gtest_main)
auvplan_warnings(port_linux_open_test)
gtest_discover_tests(port_linux_open_test
  TEST_PREFIX "port_linux."
  PROPERTIES LABELS "port_linux")

# boot_epoch and EventLoop failure paths against interposed open, read,
# write, fsync, rename, getrandom, poll, timerfd_settime and pthread_sigmask
# (its own program, for the same reason).
add_executable(port_linux_fault_test syscall_fault_test.cpp)
target_link_libraries(port_linux_fault_test PRIVATE auvplan_port_linux GTest::gtest_main
  ${CMAKE_DL_LIBS})
auvplan_warnings(port_linux_fault_test)
gtest_discover_tests(port_linux_fault_test
  TEST_PREFIX "port_linux."
  PROPERTIES LABELS "port_linux")
