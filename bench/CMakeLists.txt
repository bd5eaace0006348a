find_package(benchmark REQUIRED)
file(GLOB RMPB_BENCH_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${RMPB_BENCH_DIRS})
  # fixtures/ is configured from the top level (the CLI links it).
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/fixtures$")
    add_subdirectory(${dir})
  endif()
endforeach()
