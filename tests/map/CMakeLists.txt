add_executable(test_map
  test_edt.cpp
  test_field_view.cpp
  test_npy.cpp
  test_npy_read.cpp
  test_occupancy_raster.cpp
  test_voxel_map.cpp)
target_link_libraries(test_map PRIVATE rmpb_map rmpb_test_main)
gtest_discover_tests(test_map)
