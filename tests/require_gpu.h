#pragma once
/// REQUIRE_GPU() for GPU tests: skips the test without a usable GPU, or fails it when
/// RMPBENCH_REQUIRE_GPU=1 (the device runs set it, so a missing GPU is never a silent pass).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "rmpbench/cuda/gpu.h"

namespace rmpbench::test {

/// True if RMPBENCH_REQUIRE_GPU=1: a missing GPU is then a failure, not a skip.
inline bool gpuRequired() {
  const char* v = std::getenv("RMPBENCH_REQUIRE_GPU");
  return v != nullptr && std::string(v) == "1";
}

}  // namespace rmpbench::test

#define REQUIRE_GPU()                                                  \
  do {                                                                 \
    std::string why_;                                                  \
    if (!::rmpbench::gpuAvailable(&why_)) {                            \
      if (::rmpbench::test::gpuRequired())                             \
        GTEST_FAIL() << "RMPBENCH_REQUIRE_GPU=1 but no GPU: " << why_; \
      GTEST_SKIP() << "no GPU, test skipped: " << why_;                \
    }                                                                  \
  } while (0)
