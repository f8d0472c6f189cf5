# SocketCAN end to end: boots a Debian kernel with vcan under QEMU and runs
# auvplan-can-selftest against vcan0 there (docs/vcan_testing.md).
# Needs qemu-system-x86, busybox-static, cpio, can-utils and the Debian
# archive (first run only: the kernel .deb is cached in the build tree).
if(TARGET auvplan-can-selftest AND CMAKE_HOST_SYSTEM_NAME STREQUAL "Linux"
   AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME vcan_selftest
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_qemu.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/selftest_inside.sh $<TARGET_FILE:auvplan-can-selftest>)
  set_tests_properties(vcan_selftest PROPERTIES
    LABELS "vcan"
    TIMEOUT 400
    RUN_SERIAL TRUE)
endif()

# auvplan-node end to end on vcan0 inside the same VM: driven with cansend
# and a python-can client, checked from candump -L with the DBC.
# Host packages as above plus python3-can (for /usr/bin/python3).
if(TARGET auvplan-node AND CMAKE_HOST_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME vcan_node_e2e
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_qemu.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/node_e2e_inside.sh $<TARGET_FILE:auvplan-node>
            ${CMAKE_CURRENT_SOURCE_DIR}/node_e2e_scenario.json)
  set_tests_properties(vcan_node_e2e PROPERTIES
    LABELS "vcan"
    TIMEOUT 400
    RUN_SERIAL TRUE)
endif()

# auvplan-node under kernel-level faults in the same VM: a cangen flood far
# beyond the per-tick budget, every send refused with ENOBUFS (tc qdisc),
# a tbf trickle, controller error frames (bus-off). Checked from candump -L,
# /proc/PID/status and /proc/PID/stat by node_faults_check.py.
# Host packages as above plus iproute2 (tc).
if(TARGET auvplan-node AND CMAKE_HOST_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME vcan_node_faults
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_qemu.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/node_faults_inside.sh $<TARGET_FILE:auvplan-node>
            ${CMAKE_CURRENT_SOURCE_DIR}/node_faults_scenario.json)
  set_tests_properties(vcan_node_faults PROPERTIES
    LABELS "vcan"
    TIMEOUT 400
    RUN_SERIAL TRUE)
endif()
