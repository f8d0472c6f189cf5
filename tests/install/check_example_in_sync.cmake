# Driven by the docs_library_example_in_sync test: the code block after the
# marker line in DOC must be exactly the file EXAMPLE.
cmake_minimum_required(VERSION 3.20)
file(READ ${DOC} doc)
file(READ ${EXAMPLE} example)
set(marker "<!-- example: tests/install/consumer/main.cpp -->\n```cpp\n")
string(FIND "${doc}" "${marker}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${DOC}: no line '<!-- example: tests/install/consumer/main.cpp -->' "
                      "followed by a ```cpp block")
endif()
string(LENGTH "${marker}" marker_length)
math(EXPR begin "${at} + ${marker_length}")
string(SUBSTRING "${doc}" ${begin} -1 rest)
string(FIND "${rest}" "```\n" end)
if(end EQUAL -1)
  message(FATAL_ERROR "${DOC}: the example's ```cpp block is not closed")
endif()
string(SUBSTRING "${rest}" 0 ${end} shown)
if(NOT shown STREQUAL example)
  message(FATAL_ERROR "${DOC}: the example differs from ${EXAMPLE}; copy the file into the "
                      "block again")
endif()
message(STATUS "${DOC} shows ${EXAMPLE} unchanged")
