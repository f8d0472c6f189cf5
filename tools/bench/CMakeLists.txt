# auvplan-bench (and `auvplan bench`): the benchmark workload set, scaling curve
# and from-scratch baseline; plain C++ with std::chrono. docs/performance.md.
#   cmake --build BUILD --target auvplan-bench && BUILD/tools/bench/auvplan-bench --json bench.json
get_filename_component(AUVPLAN_BENCH_MOVINGAI_DIR
  ${CMAKE_SOURCE_DIR}/../shared/data/movingai ABSOLUTE)
add_library(auvplan_bench STATIC bench.cpp)
target_include_directories(auvplan_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auvplan_bench PUBLIC auvplan::core)
target_compile_definitions(auvplan_bench PRIVATE
  AUVPLAN_MOVINGAI_DEFAULT_DIR="${AUVPLAN_BENCH_MOVINGAI_DIR}")
auvplan_warnings(auvplan_bench)

add_executable(auvplan-bench main.cpp)
# auvplan::panic (core asserts) comes from the Linux port.
target_link_libraries(auvplan-bench PRIVATE auvplan_bench auvplan_port_linux)
auvplan_warnings(auvplan-bench)

if(NOT AUVPLAN_BUILD_BENCH)
  return()  # the programs below are for measuring by hand; no test runs them
endif()

# auvplan-profile-plan: one first plan + one replan, for callgrind and perf.
add_executable(auvplan-profile-plan profile_plan.cpp)
target_link_libraries(auvplan-profile-plan PRIVATE auvplan::core auvplan_port_linux)
target_compile_options(auvplan-profile-plan PRIVATE -g)
auvplan_warnings(auvplan-profile-plan)

# auvplan-profile-replan: the Moving AI maze replan and a fresh plan of the
# changed map, for callgrind (docs/performance.md).
add_executable(auvplan-profile-replan profile_replan.cpp)
target_link_libraries(auvplan-profile-replan PRIVATE auvplan::core auvplan_port_linux)
target_compile_options(auvplan-profile-replan PRIVATE -g)
target_compile_definitions(auvplan-profile-replan PRIVATE
  AUVPLAN_MOVINGAI_DEFAULT_DIR="${AUVPLAN_BENCH_MOVINGAI_DIR}")
auvplan_warnings(auvplan-profile-replan)

# auvplan-lattice-census: what a 3D lattice first plan touches (states,
# cells, queue), for sizing compressed lattice storage. docs/performance.md.
add_executable(auvplan-lattice-census lattice_census.cpp)
target_include_directories(auvplan-lattice-census PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auvplan-lattice-census PRIVATE auvplan::core auvplan_port_linux)
auvplan_warnings(auvplan-lattice-census)

# auvplan-distance-field-bench: incremental distance-field updates (4x4x4
# block in 128^3 at r_max 3 and 15, one isolated cell in 128x128x32 at 15),
# side by side with DynamicEDT3D (libdynamicedt3d-dev) when it is installed;
# only this program links it. docs/performance.md.
add_executable(auvplan-distance-field-bench distance_field_bench.cpp)
target_link_libraries(auvplan-distance-field-bench PRIVATE auvplan::core auvplan_port_linux)
auvplan_warnings(auvplan-distance-field-bench)
find_package(dynamicEDT3D QUIET)
if(dynamicEDT3D_FOUND)
  target_include_directories(auvplan-distance-field-bench SYSTEM PRIVATE
                             ${DYNAMICEDT3D_INCLUDE_DIRS})
  target_link_libraries(auvplan-distance-field-bench PRIVATE ${DYNAMICEDT3D_LIBRARIES})
  target_compile_definitions(auvplan-distance-field-bench PRIVATE AUVPLAN_HAVE_DYNAMICEDT3D)
else()
  message(WARNING "DynamicEDT3D not found (libdynamicedt3d-dev): "
                  "auvplan-distance-field-bench runs without the side-by-side comparison")
endif()

# auvplan-core-bench: Google Benchmark timings of the core planner (first
# plan, incremental replan, 3D first plan) and its memory per cell.
#   cmake --build BUILD --target auvplan-core-bench && BUILD/tools/bench/auvplan-core-bench
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: auvplan-core-bench is not built")
  return()
endif()

add_executable(auvplan-core-bench core_bench.cpp)
target_link_libraries(auvplan-core-bench PRIVATE auvplan::core auvplan_port_linux
                      benchmark::benchmark)
auvplan_warnings(auvplan-core-bench)
