# Host programs. tools/firmware is bare-metal only and is added by the
# top-level CMakeLists.txt when AUVPLAN_BARE_METAL is ON; its host twin
# (firmware/host) is built here.
foreach(sub cli bench example can node sim firmware/host)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
