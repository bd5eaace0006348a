add_executable(bench_chomp bench_chomp.cpp)
target_link_libraries(bench_chomp PRIVATE rmpb_planners benchmark::benchmark rmpb_options)
