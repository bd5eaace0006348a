# Hypothesis tests against reference values, the comparison on made-up runs, and (through the
# built binary) export, exact reproducibility and the compare CLI on a tiny real experiment.
add_executable(test_regress test_hypothesis.cpp test_compare.cpp test_export.cpp)
target_link_libraries(test_regress PRIVATE rmpb_regress rmpb_test_main)
gtest_discover_tests(test_regress)
# Through the binary: not in the sanitizer build (scripts/test.sh builds test_regress alone there).
if(TARGET rmpbench AND NOT RMPBENCH_SANITIZE)
  add_executable(test_regress_runs test_runs.cpp)
  target_link_libraries(test_regress_runs PRIVATE rmpb_regress rmpb_test_main)
  target_compile_definitions(test_regress_runs PRIVATE RMPBENCH_BIN="$<TARGET_FILE:rmpbench>")
  add_dependencies(test_regress_runs rmpbench)
  gtest_discover_tests(test_regress_runs DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  # The committed baseline: run experiments/baseline.json, compare with results/baseline/,
  # fail on a significant drop (prints the table).
  add_test(NAME baseline_regression
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_baseline.sh $<TARGET_FILE:rmpbench>)
  set_tests_properties(baseline_regression PROPERTIES TIMEOUT 900 LABELS baseline)
endif()
