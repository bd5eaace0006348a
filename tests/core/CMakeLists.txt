add_executable(test_core test_declare.cpp test_json_strict.cpp test_param_schema.cpp
  test_line_appender.cpp test_float_round.cpp test_text.cpp)
target_link_libraries(test_core PRIVATE rmpb_experiment rmpb_planners_internal rmpb_test_main)
target_compile_definitions(test_core PRIVATE RMPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_core)
