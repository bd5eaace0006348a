# The conformance suite, run over every registered planner type (the built-ins and the toy
# planner of toy/, which tests register with one line: registryWithToy()).
add_executable(test_planners test_conformance.cpp toy/toy_planner.cpp)
target_include_directories(test_planners PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_planners PRIVATE rmpb_experiment rmpb_test_main)
gtest_discover_tests(test_planners)
