# One library with every planner; each planner lives in its own folder and registers itself with
# one line in src/registry.cpp.
file(GLOB RMPB_PLANNER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER RMPB_PLANNER_SOURCES EXCLUDE REGEX "/include/")
add_library(rmpb_planners ${RMPB_PLANNER_SOURCES})
target_include_directories(rmpb_planners PUBLIC include ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rmpb_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(rmpb_planners PUBLIC rmpb_sim rmpb_policy rmpb_map rmpb_worlds rmpb_core
  PRIVATE ${OMPL_LIBRARIES})
