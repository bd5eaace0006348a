add_library(rmpb_experiment
  src/experiment.cpp
  src/world_files.cpp
  src/resolved.cpp
  src/trial_world.cpp
  src/preflight.cpp
  src/output.cpp
  src/record.cpp
  src/schedule.cpp
  src/run_summary.cpp
  src/runner.cpp
  src/run_timing.cpp
  src/summary.cpp
  src/stats.cpp
  src/path_store.cpp
  src/sweep.cpp
  src/merge.cpp)
target_include_directories(rmpb_experiment PUBLIC include)
find_package(ZLIB REQUIRED)  # stored paths (path_store.cpp)
target_link_libraries(rmpb_experiment PRIVATE ZLIB::ZLIB)
target_link_libraries(rmpb_experiment PUBLIC rmpb_planners rmpb_sim rmpb_map rmpb_worlds rmpb_core)
if(TARGET rmpb_collision)
  target_link_libraries(rmpb_experiment PUBLIC rmpb_collision)
endif()
if(RMPBENCH_WITH_CUDA AND TARGET rmpb_cuda)
  target_link_libraries(rmpb_experiment PUBLIC rmpb_cuda)
  target_compile_definitions(rmpb_experiment PRIVATE RMPBENCH_WITH_CUDA=1)
endif()
