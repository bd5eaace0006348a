# rmpb_collision: exact swept-sphere collision checking with FCL (conservative advancement) and
# the checker factory declared in rmpbench/sim/collision.h.
add_library(rmpb_collision
  src/fcl_checker.cpp
  src/make_checker.cpp)
target_include_directories(rmpb_collision PUBLIC include)
target_link_libraries(rmpb_collision PUBLIC rmpb_sim rmpb_worlds fcl PRIVATE rmpb_options)
