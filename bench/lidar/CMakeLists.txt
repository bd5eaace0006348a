add_executable(bench_lidar bench_lidar.cpp)
target_link_libraries(bench_lidar PRIVATE rmpb_lidar rmpb_policy rmpb_worlds benchmark::benchmark
                      rmpb_options)
target_compile_options(bench_lidar PRIVATE -ffp-contract=off)
if(RMPBENCH_WITH_CUDA AND TARGET rmpb_cuda)
  target_link_libraries(bench_lidar PRIVATE rmpb_cuda)
  target_compile_definitions(bench_lidar PRIVATE RMPBENCH_WITH_CUDA=1)
endif()
