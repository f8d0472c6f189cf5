# The host twin of the Cortex-M7 scenario firmware: the same portable
# scenario source, printing the same lines (the M7 build compares them with
# the emulator's output: firmware_m7_matches_host in build-m7).
add_executable(auvplan-firmware-host main.cpp ../scenarios/planner_scenarios.cpp)
target_include_directories(auvplan-firmware-host PRIVATE ../scenarios)
target_link_libraries(auvplan-firmware-host PRIVATE auvplan_core)
auvplan_warnings(auvplan-firmware-host)
# Bit-identical doubles across targets: no fused multiply-add anywhere
# (the M7 toolchain file says the same for its build).
target_compile_options(auvplan-firmware-host PRIVATE -ffp-contract=off)
