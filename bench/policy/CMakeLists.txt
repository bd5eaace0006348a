add_executable(bench_policy bench_policy.cpp)
target_link_libraries(bench_policy PRIVATE rmpb_bench_fixtures benchmark::benchmark rmpb_options)
# the cpu/pair cases force the AVX-512 loop (detail::setAvx512Schedule, internal to rmpb_policy)
target_include_directories(bench_policy PRIVATE ${PROJECT_SOURCE_DIR}/lib/policy/src)
