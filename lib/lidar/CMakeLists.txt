# rmpb_lidar: spinning LiDAR sensor models and the CPU scan by exact ray casting of the flattened
# CSG world (docs/method.md §7). beam.h and worlds' flat_raycast.h also run on the device.
add_library(rmpb_lidar src/sensor.cpp)
target_include_directories(rmpb_lidar PUBLIC include)
target_link_libraries(rmpb_lidar PUBLIC rmpb_policy rmpb_worlds rmpb_core PRIVATE rmpb_options)
# The beam and ray-cast headers run on host and device with the same rounding: no fused mul-add.
target_compile_options(rmpb_lidar PRIVATE -ffp-contract=off)
