# A toy planner for runner tests (registered by a test with one line), and the conformance suite
# run over every registered planner type.
add_library(rmpb_toy_planner STATIC toy/toy_planner.cpp)
target_include_directories(rmpb_toy_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpb_toy_planner PUBLIC rmpb_planners PRIVATE rmpb_options)
add_executable(test_planners test_conformance.cpp)
target_link_libraries(test_planners PRIVATE rmpb_toy_planner rmpb_experiment rmpb_test_main)
gtest_discover_tests(test_planners)
