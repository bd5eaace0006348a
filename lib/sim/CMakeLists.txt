add_library(rmpb_sim src/sim_settings.cpp src/collision.cpp src/metrics.cpp src/reactive.cpp src/outcome.cpp)
target_include_directories(rmpb_sim PUBLIC include)
target_link_libraries(rmpb_sim PUBLIC rmpb_worlds rmpb_map rmpb_core)
