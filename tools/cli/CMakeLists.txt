# The `auvplan` host program: scenario files (yaml-cpp) in, JSON
# (nlohmann-json) or a summary out. Parsing stays here, never in core.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(auvplan_scenario STATIC
  scenario.cpp
  geo.cpp
  mission_export.cpp
  node_map_export.cpp
  run.cpp
  output.cpp
  output_file.cpp
  plan_command.cpp
  # plots, export, current import, Moving AI check, tuner
  progress.cpp
  map_data.cpp
  current_file.cpp
  cmd_plot.cpp
  cmd_export.cpp
  cmd_current_import.cpp
  import_common.cpp
  netcdf_file.cpp
  cmd_bathy_import.cpp
  bathy_file.cpp
  elevation_raster.cpp
  netcdf_header_check.cpp
  cmd_movingai.cpp
  cmd_tune.cpp)
target_include_directories(auvplan_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# yaml-cpp's imported target carries no include directory on Debian (its
# headers are in /usr/include), so they are system headers either way.
target_link_libraries(auvplan_scenario
  PUBLIC auvplan_core auvplan_node nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
target_compile_features(auvplan_scenario PUBLIC cxx_std_17)
auvplan_warnings(auvplan_scenario)
include(host_dependencies.cmake)

add_executable(auvplan main.cpp)
# auvplan::panic (core asserts) comes from the Linux port.
target_link_libraries(auvplan PRIVATE auvplan_scenario auvplan_bench auvplan_port_linux)
auvplan_warnings(auvplan)
install(TARGETS auvplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
