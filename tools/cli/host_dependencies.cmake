# Host dependencies of auvplan_scenario: libnetcdf for `auvplan current import`
# (Debian 12 ships netcdf.pc but no CMake package; without it the command
# says so and exits 3), threads for `tune`, and the plot script's location.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  # GLOBAL: tests/tools links the same target (tools_test)
  pkg_check_modules(NETCDF QUIET IMPORTED_TARGET GLOBAL netcdf)
endif()
if(NETCDF_FOUND)
  target_link_libraries(auvplan_scenario PRIVATE PkgConfig::NETCDF)
  target_compile_definitions(auvplan_scenario PRIVATE AUVPLAN_HAVE_NETCDF=1)
else()
  message(STATUS "auvplan: libnetcdf not found, `auvplan current import` disabled")
endif()
# GeographicLib (WGS84 tangent plane for `geo:`, the importer and mission
# export). Debian ships its FindGeographicLib.cmake outside CMake's module
# path (/usr/share/cmake/geographiclib), and a geographiclib.pc: use that.
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "auvplan: pkg-config is needed to find GeographicLib (libgeographiclib-dev)")
endif()
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET GLOBAL geographiclib)
target_link_libraries(auvplan_scenario PUBLIC PkgConfig::GEOGRAPHICLIB)
find_package(Threads REQUIRED)
target_link_libraries(auvplan_scenario PRIVATE Threads::Threads)
set_source_files_properties(cmd_plot.cpp PROPERTIES COMPILE_DEFINITIONS
  "AUVPLAN_PLOT_SCRIPT_DEFAULT=\"${PROJECT_SOURCE_DIR}/tools/plot/auvplan_plot.py\"")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot/auvplan_plot.py
                 ${PROJECT_SOURCE_DIR}/tools/plot/auvplan_animate.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/auvplan)
