add_executable(test_lidar test_lidar.cpp)
target_link_libraries(test_lidar PRIVATE rmpb_planners rmpb_lidar rmpb_sim rmpb_test_main)
# The beam and ray-cast headers must round as rmpb_lidar and the device do (no FMA).
target_compile_options(test_lidar PRIVATE -ffp-contract=off)
gtest_discover_tests(test_lidar)
