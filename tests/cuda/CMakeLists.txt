# GPU backend tests: each test skips (GTEST_SKIP) with a message when no GPU is present.
if(RMPBENCH_WITH_CUDA AND TARGET rmpb_cuda)
  add_executable(test_cuda test_cuda.cpp test_cuda_fast.cpp test_chomp_gpu.cpp
                           test_chomp_emulated.cpp)
  # test_chomp_emulated.cpp compiles lib/cuda/src/chomp_kernels.cu as host C++ (no GPU needed).
  target_include_directories(test_cuda PRIVATE ${CMAKE_SOURCE_DIR}/lib/cuda/src
                             ${CUDAToolkit_INCLUDE_DIRS})
  target_link_libraries(test_cuda PRIVATE rmpb_cuda rmpb_policy rmpb_sim rmpb_worlds rmpb_map
                        rmpb_planners_internal rmpb_test_main)
  gtest_discover_tests(test_cuda DISCOVERY_MODE PRE_TEST)
endif()

# `rmpbench bench` as a stand-alone program for the device machine (few shared libraries). It
# lives here because bench/ is only configured with Google Benchmark.
if(RMPBENCH_WITH_CUDA AND TARGET rmpb_cuda)
  add_executable(rmpb_bench_cuda ${CMAKE_SOURCE_DIR}/bench/cuda/bench_main.cpp
                                 ${CMAKE_SOURCE_DIR}/apps/rmpbench/cmd_bench.cpp)
  # rmpb_experiment: cmd_bench.cpp's writers refuse a run's record files (cli_checks.h, runner.h).
  target_link_libraries(rmpb_bench_cuda PRIVATE rmpb_bench_fixtures rmpb_cuda rmpb_policy rmpb_sim
                        rmpb_experiment rmpb_worlds rmpb_map rmpb_core rmpb_options CLI11::CLI11)
  target_compile_definitions(rmpb_bench_cuda PRIVATE RMPBENCH_WITH_CUDA=1)
endif()
