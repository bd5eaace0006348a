add_executable(test_core test_declare.cpp test_param_schema.cpp)
target_link_libraries(test_core PRIVATE rmpb_experiment rmpb_planners rmpb_test_main)
target_compile_definitions(test_core PRIVATE RMPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_core)
