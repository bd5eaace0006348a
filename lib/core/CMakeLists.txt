add_library(rmpb_core
  src/json_check.cpp
  src/atomic_file.cpp
  src/params.cpp
  src/system.cpp
  src/text.cpp)
target_include_directories(rmpb_core PUBLIC include)
target_link_libraries(rmpb_core PUBLIC rmpb_options Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(rmpb_core PRIVATE
  RMPBENCH_VERSION_STRING="${PROJECT_VERSION}+${RMPBENCH_GIT}")
