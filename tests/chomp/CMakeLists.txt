add_executable(test_chomp
  test_chomp_optimizer.cpp
  test_chomp_planner.cpp
  test_chomp_reference.cpp
  test_chomp_core.cpp)
target_link_libraries(test_chomp PRIVATE rmpb_planners_internal rmpb_test_main)
gtest_discover_tests(test_chomp)
