# install_consumer: install this build into a scratch prefix, then configure,
# build and run a separate project that uses find_package(auvplan).
# A relative toolchain path means the build tree first, then the source tree
# (as cmake reads it); the consumer is configured elsewhere, so pass it absolute.
set(_toolchain "")
if(CMAKE_TOOLCHAIN_FILE)
  foreach(_base ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    get_filename_component(_candidate "${CMAKE_TOOLCHAIN_FILE}" ABSOLUTE BASE_DIR ${_base})
    if(NOT _toolchain AND EXISTS "${_candidate}")
      set(_toolchain "${_candidate}")
    endif()
  endforeach()
endif()
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DAUVPLAN_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONFIG=$<CONFIG>
    -DTOOLCHAIN_FILE=${_toolchain}
    -DEIGEN3_DIR=${Eigen3_DIR}
    "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS "install" TIMEOUT 300)

# docs/library.md shows consumer/main.cpp: the copy must stay identical.
add_test(NAME docs_library_example_in_sync
  COMMAND ${CMAKE_COMMAND}
    -DDOC=${PROJECT_SOURCE_DIR}/docs/library.md
    -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_example_in_sync.cmake)
set_tests_properties(docs_library_example_in_sync PROPERTIES LABELS "install")
