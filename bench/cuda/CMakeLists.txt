# bench_gpu: the GPU cases of bench/fixtures under Google Benchmark's main (CUDA builds only).
# rmpb_bench_cuda (bench_main.cpp, `rmpbench bench` alone) is defined in tests/cuda.
if(RMPBENCH_WITH_CUDA AND TARGET rmpb_cuda)
  add_executable(bench_gpu bench_gpu.cpp)
  target_link_libraries(bench_gpu PRIVATE rmpb_bench_fixtures benchmark::benchmark rmpb_options)
endif()
