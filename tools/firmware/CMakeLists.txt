# Bare-metal example (AUVPLAN_BARE_METAL, arm-none-eabi): proves that core,
# node and a hal port link without an OS or heap, and reports their flash and
# static RAM.
add_executable(auvplan-firmware-example main.cpp)
set_target_properties(auvplan-firmware-example PROPERTIES SUFFIX ".elf")
auvplan_warnings(auvplan-firmware-example)
auvplan_embedded_flags(auvplan-firmware-example)
target_link_libraries(auvplan-firmware-example PRIVATE auvplan_core)
if(TARGET auvplan_node)
  target_link_libraries(auvplan-firmware-example PRIVATE auvplan_node)
endif()
target_link_options(auvplan-firmware-example PRIVATE
  -Wl,-Map=$<TARGET_FILE_DIR:auvplan-firmware-example>/auvplan-firmware-example.map)

# text = flash (code + constants), data = initialised RAM (also in flash),
# bss = zeroed RAM (the static arena lives here). Sections the example does
# not use are dropped by --gc-sections, so this is what a vehicle would carry.
get_filename_component(_bin_dir ${CMAKE_CXX_COMPILER} DIRECTORY)
find_program(AUVPLAN_SIZE_TOOL NAMES arm-none-eabi-size size HINTS ${_bin_dir})
if(AUVPLAN_SIZE_TOOL)
  add_custom_command(TARGET auvplan-firmware-example POST_BUILD
    COMMAND ${AUVPLAN_SIZE_TOOL} --format=berkeley $<TARGET_FILE:auvplan-firmware-example>
    COMMENT "Code size and static RAM (bytes) of the firmware example")
endif()

# The linked image must hold no heap, exception, RTTI or stdio symbol (what
# the linker pulled in for the whole program, port vtables included): the
# build fails otherwise (tools/checks/check_firmware_symbols.sh).
find_program(AUVPLAN_NM_TOOL NAMES arm-none-eabi-nm nm HINTS ${_bin_dir})
add_custom_command(TARGET auvplan-firmware-example POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E env NM=${AUVPLAN_NM_TOOL}
          ${PROJECT_SOURCE_DIR}/tools/checks/check_firmware_symbols.sh
          $<TARGET_FILE:auvplan-firmware-example>
  COMMENT "No heap, exception, RTTI or stdio symbols in the linked firmware")

# ---- the scenario firmware for QEMU's mps2-an500 (Cortex-M7) ---------------
# The portable scenarios (scenarios/, also built for the host as
# auvplan-firmware-host) on a startup and linker script for the board's
# memory map, output by semihosting. firmware_m7_matches_host runs it in
# qemu-system-arm and compares its lines with the host twin's
# (tools/firmware/run_m7_qemu.sh; docs/performance.md, Cortex-M7 section).
enable_language(ASM)
add_executable(auvplan-m7-scenarios
  qemu/startup.S qemu/main.cpp scenarios/planner_scenarios.cpp)
set_target_properties(auvplan-m7-scenarios PROPERTIES SUFFIX ".elf"
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/qemu/mps2_an500.ld)
target_include_directories(auvplan-m7-scenarios PRIVATE scenarios)
auvplan_embedded_flags(auvplan-m7-scenarios)
target_compile_options(auvplan-m7-scenarios PRIVATE $<$<COMPILE_LANGUAGE:CXX>:
  -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Wnon-virtual-dtor
  -Wold-style-cast -Werror>)
target_link_libraries(auvplan-m7-scenarios PRIVATE auvplan_core)
target_link_options(auvplan-m7-scenarios PRIVATE -nostartfiles
  -T${CMAKE_CURRENT_SOURCE_DIR}/qemu/mps2_an500.ld
  -Wl,-Map=$<TARGET_FILE_DIR:auvplan-m7-scenarios>/auvplan-m7-scenarios.map)
add_custom_command(TARGET auvplan-m7-scenarios POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E env NM=${AUVPLAN_NM_TOOL}
          ${PROJECT_SOURCE_DIR}/tools/checks/check_firmware_symbols.sh
          $<TARGET_FILE:auvplan-m7-scenarios>
  COMMENT "No heap, exception, RTTI or stdio symbols in the scenario firmware")

# The host twin lives in the host build; its default place is the host build
# directory that tools/run_tests.sh uses. AUVPLAN_FIRMWARE_HOST (environment,
# at test time) overrides it.
set(AUVPLAN_FIRMWARE_HOST
  "${PROJECT_SOURCE_DIR}/build/tools/firmware/host/auvplan-firmware-host"
  CACHE FILEPATH "The host build's auvplan-firmware-host, compared with the M7 image")
add_test(NAME firmware_m7_matches_host
  COMMAND ${PROJECT_SOURCE_DIR}/tools/firmware/run_m7_qemu.sh compare
          $<TARGET_FILE:auvplan-m7-scenarios> ${AUVPLAN_FIRMWARE_HOST})
set_tests_properties(firmware_m7_matches_host PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
