// libFuzzer target: trials.jsonl as --resume reads it (docs/formats.md, trials.jsonl): the input
// is the file; lines that are not records are counted, never fatal, and the records it keeps
// can be summarized.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/experiment/runner.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rmpbench;
  static const struct TempFile {  // removed at exit
    std::string path;
    ~TempFile() { std::remove(path.c_str()); }
  } tmp{(std::filesystem::temp_directory_path() /
         ("rmpbench_fuzz_trials_" + std::to_string(::getpid()) + ".jsonl"))
            .string()};
  const std::string& path = tmp.path;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const TrialFile file = readTrialFile(path);
  (void)summarizeTrials(file.records);
  for (const auto& r : file.records) (void)r.dump();  // what a resume writes back
  return 0;
}
