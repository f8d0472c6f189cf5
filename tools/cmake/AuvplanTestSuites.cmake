# Helpers for test folders that put several test files into one executable
# (fewer binaries: fewer links and one copy of GoogleTest's main per folder).
#
# auvplan_gtest_filter(OUT FILE...)
#   Sets OUT to a --gtest_filter pattern that selects exactly the tests
#   defined in FILE... : the suite names of their TEST/TEST_F/TEST_P/
#   TYPED_TEST(_P) macros, as "Suite.*" plus the instantiated forms
#   "*/Suite.*" (TEST_P) and "Suite/*" (TYPED_TEST). Relative paths are
#   relative to the calling directory. Fails the configure step when a file
#   defines no test, so that a CTest test can never run zero tests.
#
# auvplan_gtest_add(TARGET NAME FILTER [ARGS...])
#   add_test(NAME NAME COMMAND TARGET --gtest_filter=FILTER ARGS...).
#   The CTest test fails if the filter selects no test (GoogleTest itself
#   would pass): --gtest_fail_if_no_test... does not exist in every
#   GoogleTest, so the check is a FAIL_REGULAR_EXPRESSION on the count line.
function(auvplan_gtest_filter out)
  set(suites "")
  foreach(file ${ARGN})
    get_filename_component(path ${file} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    # re-configure when the file changes: a new suite joins the filter
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
    file(STRINGS ${path} lines REGEX "^[ \t]*(TEST|TEST_F|TEST_P|TYPED_TEST|TYPED_TEST_P)[ \t]*\\(")
    set(found FALSE)
    foreach(line ${lines})
      if(line MATCHES "^[ \t]*[A-Z_]+[ \t]*\\([ \t]*([A-Za-z0-9_]+)")
        list(APPEND suites ${CMAKE_MATCH_1})
        set(found TRUE)
      endif()
    endforeach()
    if(NOT found)
      message(FATAL_ERROR "auvplan_gtest_filter: no TEST(...) in ${path}")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES suites)
  set(patterns "")
  foreach(s ${suites})
    list(APPEND patterns "${s}.*" "*/${s}.*" "${s}/*")
  endforeach()
  list(JOIN patterns ":" filter)
  set(${out} "${filter}" PARENT_SCOPE)
endfunction()

function(auvplan_gtest_add target name filter)
  add_test(NAME ${name} COMMAND ${target} --gtest_filter=${filter} ${ARGN})
  set_tests_properties(${name} PROPERTIES FAIL_REGULAR_EXPRESSION "\\[==========\\] 0 tests from")
endfunction()
