# rmpb_worlds: CSG geometry, worlds (walls + geometry + start/goal), JSON IO, portable RNG and
# the random world generators of docs/method.md §2.
add_library(rmpb_worlds
  src/csg.cpp
  src/flat_world.cpp
  src/world.cpp
  src/world_io.cpp
  src/rng.cpp
  src/generator.cpp
  src/motion.cpp
  src/swept.cpp
  src/scenarios.cpp)
target_include_directories(rmpb_worlds PUBLIC include)
target_link_libraries(rmpb_worlds PUBLIC rmpb_core Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE rmpb_options)
# flat_world.h queries run on host and device with the same rounding: no fused multiply-add.
target_compile_options(rmpb_worlds PRIVATE -ffp-contract=off)
