add_executable(test_worlds
  test_csg.cpp
  test_world.cpp
  test_flat_world.cpp
  test_world_io.cpp
  test_rng.cpp
  test_generator.cpp
  test_motion.cpp)
target_link_libraries(test_worlds PRIVATE rmpb_worlds rmpb_test_main)
# test_flat_world.cpp compiles the shared flat_world.h queries: no FMA, as in rmpb_worlds.
target_compile_options(test_worlds PRIVATE -ffp-contract=off)
gtest_discover_tests(test_worlds DISCOVERY_TIMEOUT 60)
