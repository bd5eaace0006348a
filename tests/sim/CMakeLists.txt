add_executable(test_sim test_metrics.cpp test_reactive.cpp test_closed_loop.cpp
               test_observation.cpp test_vehicle.cpp test_moving_loop.cpp)
target_link_libraries(test_sim PRIVATE rmpb_planners rmpb_sim rmpb_test_main)
# The tests include closed_loop.h and must round as rmpb_sim and the device do (no FMA).
target_compile_options(test_sim PRIVATE -ffp-contract=off)
if(TARGET rmpb_collision)
  target_link_libraries(test_sim PRIVATE rmpb_collision)
endif()
gtest_discover_tests(test_sim)
