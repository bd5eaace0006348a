add_executable(test_lidar test_lidar.cpp test_lidar_batch.cpp)
target_link_libraries(test_lidar PRIVATE rmpb_planners rmpb_lidar rmpb_sim rmpb_test_main)
# The beam and ray-cast headers must round as rmpb_lidar and the device do (no FMA).
target_compile_options(test_lidar PRIVATE -ffp-contract=off)
gtest_discover_tests(test_lidar)

# GPU scan vs CPU scan: each test skips without a GPU (RMPBENCH_REQUIRE_GPU=1: fails instead).
if(RMPBENCH_WITH_CUDA AND TARGET rmpb_cuda)
  add_executable(test_lidar_gpu test_lidar_gpu.cpp)
  target_link_libraries(test_lidar_gpu PRIVATE rmpb_planners rmpb_cuda rmpb_lidar rmpb_sim rmpb_test_main)
  target_compile_options(test_lidar_gpu PRIVATE -ffp-contract=off)
  gtest_discover_tests(test_lidar_gpu DISCOVERY_MODE PRE_TEST)
endif()
