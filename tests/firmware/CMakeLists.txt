# The scenario firmware's built-in paper map (tools/firmware/scenarios/)
# against the scenario file it stands for, planned by the CLI: same pop-ups,
# paths, costs (bit for bit) and flown path. The M7 image itself is compared
# with the host twin in the M7 build (firmware_m7_matches_host).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND AND TARGET auvplan AND TARGET auvplan-firmware-host)
  add_test(NAME firmware_scenarios_match_cli
    COMMAND ${Python3_EXECUTABLE}
            ${PROJECT_SOURCE_DIR}/tools/firmware/check_scenario_definition.py
            $<TARGET_FILE:auvplan> $<TARGET_FILE:auvplan-firmware-host>
            ${PROJECT_SOURCE_DIR}/tools/scenarios/paper/map3d_dynamic.yaml)
  set_tests_properties(firmware_scenarios_match_cli PROPERTIES LABELS "tools" TIMEOUT 60)
endif()
