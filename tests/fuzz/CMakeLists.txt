# Fuzz targets (docs/reliability.md). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput and is built two ways:
#  - always: fuzz_<name>_replay (replay_main.cpp), a CTest test that runs the
#    committed corpus/<name>/ and regressions/<name>/ inputs once each, with
#    whatever compiler and flags the build uses (labels fuzz;replay);
#  - with -DAUVPLAN_FUZZ=ON (clang, -fsanitize=fuzzer-no-link,address,undefined
#    in CMAKE_CXX_FLAGS): fuzz_<name>, the libFuzzer binary that
#    tools/checks/run_fuzzers.sh runs for a bounded time.
option(AUVPLAN_FUZZ "Build the libFuzzer binaries (clang)" OFF)

set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(AUVPLAN_FUZZ_TARGETS "" CACHE INTERNAL "")

function(auvplan_fuzz_target name)
  cmake_parse_arguments(arg "" "" "LIBS;FUZZ_OPTIONS" ${ARGN})
  set(src ${_fuzz_dir}/fuzz_${name}.cpp ${_fuzz_dir}/fuzz_support.cpp)
  add_executable(fuzz_${name}_replay ${src} ${_fuzz_dir}/replay_main.cpp)
  target_link_libraries(fuzz_${name}_replay PRIVATE ${arg_LIBS})
  target_include_directories(fuzz_${name}_replay PRIVATE ${_fuzz_dir})
  auvplan_warnings(fuzz_${name}_replay)
  set(inputs ${_fuzz_dir}/corpus/${name})
  if(EXISTS ${_fuzz_dir}/regressions/${name})
    list(APPEND inputs ${_fuzz_dir}/regressions/${name})
  endif()
  add_test(NAME fuzz_replay.${name} COMMAND fuzz_${name}_replay ${inputs})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "fuzz;replay")
  if(AUVPLAN_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE ${arg_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${_fuzz_dir})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_compile_options(fuzz_${name} PRIVATE ${arg_FUZZ_OPTIONS})
    auvplan_warnings(fuzz_${name})
    set(AUVPLAN_FUZZ_TARGETS ${AUVPLAN_FUZZ_TARGETS} fuzz_${name} CACHE INTERNAL "")
  endif()
endfunction()

auvplan_fuzz_target(can_decode LIBS auvplan_node)
# node_frames: -O2 (the build's -O1 left Eigen's small vector operations
# as calls; the planner's edge costs were half of the target's time) and
# no coverage instrumentation in Eigen (sancov_ignore_eigen.txt).
auvplan_fuzz_target(node_frames LIBS auvplan_node FUZZ_OPTIONS -O2
  -fsanitize-coverage-ignorelist=${_fuzz_dir}/sancov_ignore_eigen.txt)
auvplan_fuzz_target(planner LIBS auvplan_core)
auvplan_fuzz_target(node_map LIBS auvplan_node)
if(TARGET auvplan_scenario)
  auvplan_fuzz_target(scenario LIBS auvplan_scenario)
  auvplan_fuzz_target(movingai LIBS auvplan_scenario)
  auvplan_fuzz_target(current_import LIBS auvplan_scenario)
endif()

if(AUVPLAN_FUZZ)
  add_custom_target(fuzzers DEPENDS ${AUVPLAN_FUZZ_TARGETS})
endif()
