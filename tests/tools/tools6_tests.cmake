# Tests of the issue-6 subcommands; data in data6/, fixtures made in the tests.
find_package(nlohmann_json 3 REQUIRED)
add_executable(tools6_test tools6_test.cpp current_import_test.cpp tune_test.cpp)
target_link_libraries(tools6_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(tools6_test PRIVATE
  AUVPLAN_CLI="$<TARGET_FILE:auvplan>"
  AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
auvplan_warnings(tools6_test)
add_dependencies(tools6_test auvplan)
foreach(suite Movingai Export Plot CurrentImport CurrentImportHostile CurrentFile Tune)
  string(TOLOWER ${suite} lower)
  add_test(NAME tools_${lower} COMMAND tools6_test --gtest_filter=${suite}.*)
  set_tests_properties(tools_${lower} PROPERTIES LABELS "tools" TIMEOUT 60)
endforeach()

# The NetCDF classic header check (tools/cli/netcdf_header_check.h) on its
# own; with libnetcdf (found once, in tools/cli/tools6.cmake) it also opens
# what the check accepts.
add_executable(netcdf_check_test netcdf_header_check_test.cpp)
target_link_libraries(netcdf_check_test PRIVATE auvplan_scenario GTest::gtest_main)
target_compile_definitions(netcdf_check_test PRIVATE AUVPLAN_CLI="$<TARGET_FILE:auvplan>")
if(TARGET PkgConfig::NETCDF)
  target_link_libraries(netcdf_check_test PRIVATE PkgConfig::NETCDF)
  target_compile_definitions(netcdf_check_test PRIVATE AUVPLAN_TEST_HAVE_NETCDF=1)
endif()
auvplan_warnings(netcdf_check_test)
add_test(NAME tools_netcdfcheck COMMAND netcdf_check_test)
set_tests_properties(tools_netcdfcheck PROPERTIES LABELS "tools" TIMEOUT 120)
