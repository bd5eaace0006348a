# Stored paths, the render legend, the plot script and `rmpbench reproduce --quick` end to end
# (docs/reproduce.md).
add_executable(test_report test_report.cpp)
target_link_libraries(test_report PRIVATE rmpb_experiment rmpb_test_main)
if(TARGET rmpb_render)
  target_link_libraries(test_report PRIVATE rmpb_render)
  target_compile_definitions(test_report PRIVATE RMPBENCH_TEST_RENDER=1)
endif()
gtest_discover_tests(test_report)

find_program(RMPB_SYSTEM_PYTHON /usr/bin/python3)
if(RMPB_SYSTEM_PYTHON)
  add_test(NAME plot_results_script
           COMMAND ${RMPB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_plots.py
                   ${CMAKE_SOURCE_DIR}/scripts/plot_results.py)
  add_test(NAME plot_sweep_script
           COMMAND ${RMPB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep.py
                   ${CMAKE_SOURCE_DIR}/scripts/plot_sweep.py)
  add_test(NAME halton_figure_script
           COMMAND ${RMPB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_halton.py
                   ${CMAKE_SOURCE_DIR}/scripts/plot_halton.py)
  add_test(NAME report_lidar_rate_figure
           COMMAND ${RMPB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_lidar_rate.py
                   ${CMAKE_SOURCE_DIR}/scripts)
  add_test(NAME report_bench_table_script
           COMMAND ${RMPB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_table.py
                   ${CMAKE_SOURCE_DIR}/scripts)
  add_test(NAME report_statistics
           COMMAND ${RMPB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_stats.py
                   ${CMAKE_SOURCE_DIR}/scripts)
  if(TARGET rmpbench AND TARGET rmpb_render)
    # A tiny protocol (RMPBENCH_REPRODUCE_TINY=1: 1 seed, 0 and 50 obstacles) through every stage.
    add_test(NAME reproduce_quick
             COMMAND ${RMPB_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_reproduce.py
                     $<TARGET_FILE:rmpbench>)
    set_tests_properties(reproduce_quick PROPERTIES TIMEOUT 900
                         ENVIRONMENT "RMPBENCH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endif()
endif()
