# The benchmark fixtures' state sampler, and `rmpbench bench` through the built binary (option
# parsing, exit codes, JSON shape on a short CPU run; no timing thresholds).
if(TARGET rmpb_bench_fixtures AND TARGET rmpbench)
  add_executable(test_bench test_bench.cpp)
  target_link_libraries(test_bench PRIVATE rmpb_bench_fixtures rmpb_test_main)
  target_compile_definitions(test_bench PRIVATE RMPBENCH_BIN="$<TARGET_FILE:rmpbench>")
  add_dependencies(test_bench rmpbench)
  gtest_discover_tests(test_bench)
endif()
