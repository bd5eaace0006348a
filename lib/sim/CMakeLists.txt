add_library(rmpb_sim src/sim_settings.cpp src/collision.cpp src/metrics.cpp src/reactive.cpp
            src/field_sources.cpp src/outcome.cpp src/lidar_trial.cpp)
target_include_directories(rmpb_sim PUBLIC include)
target_link_libraries(rmpb_sim PUBLIC rmpb_lidar rmpb_policy rmpb_worlds rmpb_map rmpb_core)
# closed_loop.h is also compiled by nvcc (-fmad=false): the host must not fuse its products and
# sums either, also under RMPBENCH_NATIVE (-march=native enables FMA; GCC contracts by default).
target_compile_options(rmpb_sim PRIVATE -ffp-contract=off)
