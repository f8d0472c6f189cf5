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
# GDAL (GeoTIFF for `auvplan bathy import`): optional, it adds ~100 Debian
# packages. Without it a GeoTIFF input is refused with "built without GDAL"
# and the GeoTIFF tests skip. GDAL lives in the loadable module auvplan_gdal
# that only the import's child process dlopens: linked into auvplan, its ~70
# shared libraries cost every auvplan run ~0.1 s of start-up.
find_package(GDAL CONFIG QUIET)
if(NOT GDAL_FOUND)
  find_package(GDAL QUIET)
endif()
if(TARGET GDAL::GDAL)
  # tests/tools links it too (the GeoTIFF fixture writer)
  set_target_properties(GDAL::GDAL PROPERTIES IMPORTED_GLOBAL TRUE)
  add_library(auvplan_gdal MODULE elevation_gdal.cpp)
  set_target_properties(auvplan_gdal PROPERTIES PREFIX "")
  target_link_libraries(auvplan_gdal PRIVATE GDAL::GDAL)
  target_compile_features(auvplan_gdal PRIVATE cxx_std_17)
  auvplan_warnings(auvplan_gdal)
  target_compile_definitions(auvplan_scenario PRIVATE
    AUVPLAN_GDAL_MODULE_BUILD="$<TARGET_FILE:auvplan_gdal>"
    AUVPLAN_GDAL_MODULE_INSTALLED="${CMAKE_INSTALL_LIBDIR}/auvplan/auvplan_gdal.so")
  target_link_libraries(auvplan_scenario PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(auvplan_scenario auvplan_gdal)
  install(TARGETS auvplan_gdal LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/auvplan)
  message(STATUS "auvplan: GDAL ${GDAL_VERSION} found, GeoTIFF bathymetry import enabled")
else()
  message(STATUS "auvplan: GDAL not found, GeoTIFF bathymetry import disabled (libgdal-dev)")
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
