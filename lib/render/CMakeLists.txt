# rmpb_render: off-screen OSMesa rendering of worlds and trajectories to PNG (docs/method.md §8.5).
# CGAL is confined to one translation unit in its own static library, so its headers and flags
# (-frounding-math) touch nothing else.
if(NOT TARGET PkgConfig::OSMESA)
  message(STATUS "rmpb_render: OSMesa not found, renderer disabled")
  return()
endif()
find_package(CGAL CONFIG REQUIRED)

add_library(rmpb_render_cgal STATIC src/csg_mesh_cgal.cpp)
target_include_directories(rmpb_render_cgal PRIVATE include)
target_link_libraries(rmpb_render_cgal PRIVATE CGAL::CGAL rmpb_worlds rmpb_options)
set_target_properties(rmpb_render_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(rmpb_render
  src/mesh.cpp
  src/csg_mesh.cpp
  src/png_io.cpp
  src/renderer.cpp
  src/world_scene.cpp
  src/legend.cpp
  src/scan_figure.cpp)
target_include_directories(rmpb_render PUBLIC include)
target_link_libraries(rmpb_render
  PUBLIC rmpb_worlds rmpb_core Eigen3::Eigen
  PRIVATE rmpb_render_cgal PkgConfig::OSMESA PNG::PNG rmpb_options)
