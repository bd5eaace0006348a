add_executable(test_experiment test_runner.cpp test_judge.cpp test_resume.cpp test_summary.cpp
  test_stats.cpp)
target_link_libraries(test_experiment PRIVATE rmpb_experiment rmpb_toy_planner rmpb_test_main)
gtest_discover_tests(test_experiment)
