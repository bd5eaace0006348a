# One library with every planner; each planner lives in its own folder and registers itself with
# one line in src/registry.cpp. Only include/ is public: the planner folders (chomp/, ompl/, ...)
# are private so they never shadow the real <ompl/...> or other headers of a consumer.
file(GLOB RMPB_PLANNER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER RMPB_PLANNER_SOURCES EXCLUDE REGEX "/include/")
if(NOT RMPBENCH_WITH_CUDA)
  list(FILTER RMPB_PLANNER_SOURCES EXCLUDE REGEX "_gpu\\.cpp$")  # batch factories on the GPU
endif()
add_library(rmpb_planners ${RMPB_PLANNER_SOURCES})
target_include_directories(rmpb_planners PUBLIC include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rmpb_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(rmpb_planners PUBLIC rmpb_sim rmpb_lidar rmpb_policy rmpb_map rmpb_worlds rmpb_core
  PRIVATE ${OMPL_LIBRARIES})
if(RMPBENCH_WITH_CUDA)
  target_link_libraries(rmpb_planners PRIVATE rmpb_cuda)
  target_compile_definitions(rmpb_planners PRIVATE RMPBENCH_WITH_CUDA=1)
endif()

# The folder headers of one planner, for that planner's own unit tests and benchmarks only.
add_library(rmpb_planners_internal INTERFACE)
target_include_directories(rmpb_planners_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpb_planners_internal INTERFACE rmpb_planners)
# The LiDAR planner inlines the beam helpers that the device also runs: no fused multiply-add.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/lidar/lidar_planner.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)
# CHOMP runs the RMPB_HD core of rmpbench/planners/chomp_core.h, which the GPU batch runs too
# (built with -fmad=false): no fused multiply-add here either (docs/method.md §6.5).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/chomp/chomp_optimizer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/chomp/chomp_planner.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
