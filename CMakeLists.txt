cmake_minimum_required(VERSION 3.24)
project(rmpbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(RMPBENCH_CUDA AUTO CACHE STRING "CUDA backend: AUTO (on when nvcc is found), ON, OFF")
set_property(CACHE RMPBENCH_CUDA PROPERTY STRINGS AUTO ON OFF)
option(RMPBENCH_WERROR "Treat warnings as errors" OFF)
option(RMPBENCH_SANITIZE "Build with AddressSanitizer and UBSan (CPU code)" OFF)
option(RMPBENCH_BENCHMARKS "Build Google Benchmark targets" ON)
option(RMPBENCH_RENDER "Build the OSMesa/CGAL renderer (rmpbench render)" ON)
option(RMPBENCH_NATIVE "Tune for this CPU (-march=native); off for portable builds" OFF)

include(cmake/Cuda.cmake)
include(cmake/Warnings.cmake)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
find_package(GTest REQUIRED)

# Version string baked into result files.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE RMPBENCH_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RMPBENCH_GIT)
  set(RMPBENCH_GIT "unknown")
endif()

enable_testing()

# Modules in data-flow order (docs/architecture.md).
set(RMPB_MODULES lib/core worlds lib/map lib/policy lib/lidar lib/sim lib/collision planners)
if(RMPBENCH_WITH_CUDA)
  list(APPEND RMPB_MODULES lib/cuda)  # same interfaces as the CPU backend; used by the runner
endif()
list(APPEND RMPB_MODULES lib/experiment)
list(APPEND RMPB_MODULES lib/regress)  # compare, export: reads finished runs
if(RMPBENCH_RENDER)
  list(APPEND RMPB_MODULES lib/render)
endif()
foreach(module ${RMPB_MODULES})
  if(EXISTS ${CMAKE_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(bench/fixtures)  # benchmark cases: the CLI's `bench` and bench/
add_subdirectory(apps)
add_subdirectory(tests)
if(RMPBENCH_BENCHMARKS)
  add_subdirectory(bench)
endif()
