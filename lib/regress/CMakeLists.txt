# Regression and interoperability on finished runs: hypothesis tests, `rmpbench compare`,
# `rmpbench export` (OMPL benchmark logs, CSV tables).
find_package(ZLIB REQUIRED)
add_library(rmpb_regress
  src/hypothesis.cpp
  src/run_data.cpp
  src/compare.cpp
  src/success_power.cpp
  src/export_ompl.cpp
  src/export_csv.cpp)
target_include_directories(rmpb_regress PUBLIC include)
target_link_libraries(rmpb_regress PUBLIC rmpb_experiment rmpb_core ZLIB::ZLIB)
