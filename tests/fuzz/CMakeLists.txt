# libFuzzer targets, one per reader (world file, experiment file, trials.jsonl, .npy). Built only
# where the compiler links -fsanitize=fuzzer (clang): scripts/fuzz.sh configures its own folder,
# build-fuzz, with clang, ASan and UBSan. Each fuzzer is also a ctest that replays its seed corpus
# (corpus/<reader>/, kept small in the repository).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
]] RMPB_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT RMPB_HAVE_LIBFUZZER)
  return()
endif()
set(fuzz_libs_world rmpb_map rmpb_worlds rmpb_core)
set(fuzz_libs_experiment rmpb_experiment)
set(fuzz_libs_trial_line rmpb_experiment)
set(fuzz_libs_npy rmpb_map rmpb_core)
foreach(reader world experiment trial_line npy)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE ${fuzz_libs_${reader}} rmpb_options)
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${reader}_corpus
           COMMAND fuzz_${reader} -runs=0 -timeout=10 -rss_limit_mb=2048
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${reader})
endforeach()
