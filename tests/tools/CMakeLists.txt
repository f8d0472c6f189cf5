# Tests of the `auvplan` host program, in one executable, tools_test: golden
# runs of the bundled scenarios and a table of broken inputs (both drive the
# real binary; the golden test also links the scenario library to re-check
# the runs independently), the tool subcommands (plot, export, current
# import, movingai, tune; data in movingai_small/, fixtures made in the tests) and the
# NetCDF classic header check (with libnetcdf, found once in
# tools/cli/host_dependencies.cmake, it also opens what the check accepts).
if(NOT TARGET auvplan)
  return()
endif()

find_package(nlohmann_json 3 REQUIRED)
add_executable(tools_test golden_test.cpp bad_input_test.cpp movingai_export_plot_test.cpp
  current_import_test.cpp tune_test.cpp netcdf_header_check_test.cpp cli_messages_test.cpp
  run_example_test.cpp)
target_link_libraries(tools_test PRIVATE auvplan_scenario auvplan_port_linux GTest::gtest_main
                                         nlohmann_json::nlohmann_json)
target_compile_definitions(tools_test PRIVATE
  AUVPLAN_CLI="$<TARGET_FILE:auvplan>"
  AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AUVPLAN_BUILD_DIR="${CMAKE_BINARY_DIR}")
if(TARGET PkgConfig::NETCDF)
  target_link_libraries(tools_test PRIVATE PkgConfig::NETCDF)
  target_compile_definitions(tools_test PRIVATE AUVPLAN_TEST_HAVE_NETCDF=1)
endif()
auvplan_warnings(tools_test)
add_dependencies(tools_test auvplan)

# auvplan_tools_test(NAME FILTER [TIMEOUT])
function(auvplan_tools_test name filter)
  set(timeout 180)  # seconds of CPU, but minutes of wall time on a loaded 2-core machine
  if(ARGC GREATER 2)
    set(timeout ${ARGV2})
  endif()
  auvplan_gtest_add(tools_test ${name} "${filter}")
  set_tests_properties(${name} PROPERTIES LABELS "tools" TIMEOUT ${timeout})
endfunction()

auvplan_tools_test(tools_cli_golden "CliGolden.*" 300)
auvplan_gtest_filter(_cli_errors bad_input_test.cpp)
auvplan_tools_test(tools_cli_errors "${_cli_errors}" 300)
foreach(suite Movingai Export Plot CurrentImport CurrentImportHostile CurrentFile Tune)
  string(TOLOWER ${suite} lower)
  auvplan_tools_test(tools_${lower} "${suite}.*")
endforeach()
auvplan_gtest_filter(_netcdf_check netcdf_header_check_test.cpp)
auvplan_tools_test(tools_netcdfcheck "${_netcdf_check}" 120)

# Missions: sensor discovery, on_path pop-ups, waypoint targets (the scenario
# library directly; the Moving AI maze from the shared data, skipped without).
get_filename_component(AUVPLAN_MISSIONS_MOVINGAI_DIR
  ${CMAKE_SOURCE_DIR}/../shared/data/movingai ABSOLUTE)
target_sources(tools_test PRIVATE missions_test.cpp)
target_compile_definitions(tools_test PRIVATE
  AUVPLAN_MOVINGAI_DEFAULT_DIR="${AUVPLAN_MISSIONS_MOVINGAI_DIR}")
auvplan_tools_test(tools_missions "Missions.*" 600)

# Georeference (geo:, WGS84 tangent plane) and mission export (QGC .plan,
# QGC WPL 110, MOOS-IvP, GeoJSON), checked against GeographicLib's own
# Geocentric forward/reverse (geo_reference.h); ROS map_server maps as
# obstacles.
target_sources(tools_test PRIVATE geo_test.cpp mission_export_test.cpp rosmap_test.cpp)
auvplan_tools_test(tools_geo "Geo.*:RosMap.*")
auvplan_tools_test(tools_mission_export "MissionExport.*")

# Bathymetry import (NetCDF; GeoTIFF when GDAL was found: the fixture
# writer in the test uses the GDAL API, and the GeoTIFF cases skip loudly
# without it) and the bathymetry obstacle files.
target_sources(tools_test PRIVATE bathy_import_test.cpp)
if(TARGET GDAL::GDAL)
  target_link_libraries(tools_test PRIVATE GDAL::GDAL)
  target_compile_definitions(tools_test PRIVATE AUVPLAN_TEST_HAVE_GDAL=1)
endif()
auvplan_tools_test(tools_bathy_import "BathyImport.*:BathyFile.*")
auvplan_tools_test(tools_bathy_hostile "BathyImportHostile.*")

# Error texts, the summary's path and legend, plot's event layers.
auvplan_tools_test(tools_cli_messages "CliMessages.*")
# tools/run_example.sh --json: stdout is the JSON alone. It re-runs cmake
# and the build of `auvplan` in this tree (a no-op when up to date): alone.
auvplan_tools_test(tools_run_example "RunExample.*" 300)
set_tests_properties(tools_run_example PROPERTIES RUN_SERIAL TRUE)

# The docs stand alone: every link resolves inside the repository, no doc
# names a file outside it (tests/tools/check_doc_links.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME tools_doc_links
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_links.py ${PROJECT_SOURCE_DIR})
  # Every Python module the repository's scripts import is a Debian package
  # listed in tools/packages.txt, so that no test skips on the README's set-up.
  add_test(NAME tools_python_packages
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_python_packages.py
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools_doc_links tools_python_packages PROPERTIES LABELS "tools" TIMEOUT 60)
endif()

# Node maps: YAML -> node map -> node gives the same plans (bundled
# scenarios, 2D and 3D), and `auvplan export --node-map` writes those bytes.
target_sources(tools_test PRIVATE node_map_roundtrip_test.cpp)
auvplan_tools_test(tools_node_map "Scenarios/NodeMapRoundTrip.*:NodeMapExport.*")
