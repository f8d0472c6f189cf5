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
