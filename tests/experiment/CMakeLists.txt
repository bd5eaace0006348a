# The toy planner of tests/planners/toy is compiled in directly, so this folder builds alone
# (RMPBENCH_TEST_DIRS=experiment).
add_executable(test_experiment test_runner.cpp test_judge.cpp test_resume.cpp test_summary.cpp
  test_stats.cpp test_sweep.cpp test_overlap.cpp test_schedule.cpp test_parse_checks.cpp test_run_contract.cpp
  test_world_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../planners/toy/toy_planner.cpp)
target_include_directories(test_experiment PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../planners)
target_link_libraries(test_experiment PRIVATE rmpb_experiment rmpb_test_main)
gtest_discover_tests(test_experiment)
