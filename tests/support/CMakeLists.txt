# Support code shared by several test folders.

# The counting allocator (counting_alloc.h): replaces the global allocation
# functions of whatever executable links it, so only the allocation tests
# link it, each as its own executable. Include as "support/counting_alloc.h".
add_library(auvplan_test_counting_alloc STATIC counting_alloc.cpp)
target_include_directories(auvplan_test_counting_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(auvplan_test_counting_alloc PUBLIC cxx_std_17)
auvplan_warnings(auvplan_test_counting_alloc)

add_executable(test_counting_alloc counting_alloc_test.cpp)
target_link_libraries(test_counting_alloc PRIVATE auvplan_test_counting_alloc GTest::gtest_main)
auvplan_warnings(test_counting_alloc)
add_test(NAME support_counting_alloc COMMAND test_counting_alloc)
set_tests_properties(support_counting_alloc PROPERTIES LABELS "support")
