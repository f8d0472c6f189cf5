# SocketCAN end to end: each test boots a Debian kernel with vcan under QEMU
# (tests/vcan/run_in_qemu.sh) and runs one script inside (docs/vcan_testing.md).
# Host packages: qemu-system-x86, busybox-static, cpio, can-utils, iproute2
# (tc), python3-can (for /usr/bin/python3) and the Debian archive (first run
# only: the kernel .deb is cached in the build tree).
# The aarch64 cross build (tools/run_tests.sh, stage "aarch64: ctest"): its
# static auvplan-node in an arm64 VM (qemu-system-aarch64, Debian's arm64
# kernel and user land; AUVPLAN_VCAN_ARCH=aarch64), through the e2e checks
# of vcan_node_e2e: the same script, the node loading the e2e scenario's
# node map (the build has no scenario reader), a 10 s soak instead of 20,
# no sim mission and no python-can client (no Python in the guest: the
# checks run on the host after the VM). The soak's plan 1 must hash as
# node_e2e.plan, as on the host build. Label vcan, like the host's.
if(CMAKE_HOST_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_CROSSCOMPILING
   AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  if(TARGET auvplan-node)
    set(_map ${CMAKE_SOURCE_DIR}/tests/node/maps/node_e2e.avnm)
    add_test(NAME vcan_aarch64_node_e2e
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_qemu.sh ${CMAKE_BINARY_DIR}
              ${CMAKE_CURRENT_SOURCE_DIR}/node_e2e_inside.sh $<TARGET_FILE:auvplan-node>
              ${CMAKE_CURRENT_SOURCE_DIR}/node_e2e_scenario.json vcan0 - - 10 ${_map} ${_map})
    # not run under the cross build's emulator: run_in_qemu.sh is a host script
    set_tests_properties(vcan_aarch64_node_e2e PROPERTIES LABELS "vcan" TIMEOUT 400
      ENVIRONMENT AUVPLAN_VCAN_ARCH=aarch64 COST 1000)  # started first: the longest test
    # The fault test too (the faults scenario's node map), by hand only:
    # label heavy, which the CI stage leaves out (a 75-80 s VM run, over its
    # time budget); `ctest --test-dir build-aarch64 -L vcan` runs both.
    add_test(NAME vcan_aarch64_node_faults
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_qemu.sh ${CMAKE_BINARY_DIR}
              ${CMAKE_CURRENT_SOURCE_DIR}/node_faults_inside.sh $<TARGET_FILE:auvplan-node>
              ${CMAKE_CURRENT_SOURCE_DIR}/node_faults_scenario.json vcan0
              ${CMAKE_SOURCE_DIR}/tests/node/maps/node_faults.avnm)
    set_tests_properties(vcan_aarch64_node_faults PROPERTIES LABELS "vcan;heavy" TIMEOUT 400
      ENVIRONMENT AUVPLAN_VCAN_ARCH=aarch64 RESOURCE_LOCK vcan_vm_aarch64)
    set_tests_properties(vcan_aarch64_node_e2e PROPERTIES RESOURCE_LOCK vcan_vm_aarch64)
  endif()
  return()
endif()
if(NOT (CMAKE_HOST_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING))
  return()
endif()

# auvplan_vcan_test(NAME TARGET SCRIPT [ARGS...]): SCRIPT runs in the VM with
# the target's binary and ARGS; label vcan, one VM at a time.
function(auvplan_vcan_test name target script)
  if(NOT TARGET ${target})
    return()
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_qemu.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:${target}> ${ARGN})
  # One VM at a time (RESOURCE_LOCK), the other tests beside it: the guest's
  # one vCPU is one host thread, so a 2-core machine runs a VM and a test.
  set_tests_properties(${name} PROPERTIES LABELS "vcan" TIMEOUT 400 RESOURCE_LOCK vcan_vm
                                   COST 1000)  # started first: the longest chain
endfunction()

# SocketCanBus against vcan0: filters, kernel timestamps, error frames, drops.
auvplan_vcan_test(vcan_selftest auvplan-can-selftest selftest_inside.sh)

# auvplan-node end to end: driven with cansend and a python-can client,
# checked from candump -L with the DBC.
# With auvplan-sim built, the same VM then runs one mission: node + sim on
# vcan0, obstacles found by the sim's sonar (sim_mission_scenario.json).
if(TARGET auvplan-sim)
  # The soak's node loads the scenario's node map (tests/node/maps/node_e2e.avnm,
  # kept current by tools_node_map): node maps on the bus, no extra boot.
  # 60 s of soak (12 windows of 5 s); ten minutes by hand (docs/vcan_testing.md).
  auvplan_vcan_test(vcan_node_e2e auvplan-node node_e2e_inside.sh
    ${CMAKE_CURRENT_SOURCE_DIR}/node_e2e_scenario.json vcan0 $<TARGET_FILE:auvplan-sim>
    ${CMAKE_CURRENT_SOURCE_DIR}/sim_mission_scenario.json 60
    ${CMAKE_SOURCE_DIR}/tests/node/maps/node_e2e.avnm)
else()
  auvplan_vcan_test(vcan_node_e2e auvplan-node node_e2e_inside.sh
    ${CMAKE_CURRENT_SOURCE_DIR}/node_e2e_scenario.json)
endif()

# auvplan-node under kernel-level faults: a cangen flood far beyond the
# per-tick budget, every send refused with ENOBUFS (tc qdisc), a tbf
# trickle, controller error frames (bus-off). Checked from candump -L,
# /proc/PID/status and /proc/PID/stat by node_faults_check.py.
# The same VM run ends with the restart scenario (SIGKILL and SIGTERM in the
# middle of a publication, node_restart_check.py). Its verdict is the CTest
# vcan_node_restart, which reads the faults run's console log (no second
# boot): a fixture, so `ctest -R restart` runs vcan_node_faults first.
auvplan_vcan_test(vcan_node_faults auvplan-node node_faults_inside.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/node_faults_scenario.json)
if(TEST vcan_node_faults)
  set(_faults_console ${CMAKE_CURRENT_BINARY_DIR}/vcan_node_faults.console.log)
  set_tests_properties(vcan_node_faults PROPERTIES FIXTURES_SETUP vcan_faults_vm
    ENVIRONMENT AUVPLAN_VCAN_CONSOLE_COPY=${_faults_console})
  add_test(NAME vcan_node_restart
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/console_verdict.sh ${_faults_console} node_restart_check)
  set_tests_properties(vcan_node_restart PROPERTIES LABELS "vcan" FIXTURES_REQUIRED vcan_faults_vm
    TIMEOUT 10)
endif()
