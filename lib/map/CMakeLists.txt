# rmpb_map: dense voxel maps of a world (occupancy, exact signed ESDF, TSDF) and .npy export.
add_library(rmpb_map
  src/grid.cpp
  src/edt.cpp
  src/npy.cpp
  src/occupancy.cpp
  src/voxel_map.cpp)
target_include_directories(rmpb_map PUBLIC include)
target_link_libraries(rmpb_map PUBLIC rmpb_worlds rmpb_core Threads::Threads PRIVATE rmpb_options)
# The EDT's final sqrt loop only vectorizes without errno semantics (inputs are never negative).
set_source_files_properties(src/edt.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
