add_executable(bench_map bench_map.cpp)
target_link_libraries(bench_map PRIVATE rmpb_map rmpb_worlds rmpb_options benchmark::benchmark)
