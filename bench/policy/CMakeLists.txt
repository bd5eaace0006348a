add_executable(bench_policy bench_policy.cpp)
target_link_libraries(bench_policy PRIVATE rmpb_policy rmpb_map rmpb_worlds benchmark::benchmark rmpb_options)
