# The rmpbench binary as a user runs it: exit codes and one-line messages.
if(TARGET rmpbench)
  add_executable(test_cli test_cli.cpp)
  target_link_libraries(test_cli PRIVATE rmpb_worlds rmpb_test_main)
  target_compile_definitions(test_cli PRIVATE RMPBENCH_BIN="$<TARGET_FILE:rmpbench>"
                                             RMPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cli rmpbench)
  gtest_discover_tests(test_cli)
endif()
# The error contract, table-driven (docs/architecture.md "Errors").
if(TARGET rmpbench)
  add_executable(test_cli_inputs test_bad_inputs.cpp)
  target_link_libraries(test_cli_inputs PRIVATE rmpb_worlds rmpb_test_main)
  target_compile_definitions(test_cli_inputs PRIVATE RMPBENCH_BIN="$<TARGET_FILE:rmpbench>")
  add_dependencies(test_cli_inputs rmpbench)
  gtest_discover_tests(test_cli_inputs)
endif()
