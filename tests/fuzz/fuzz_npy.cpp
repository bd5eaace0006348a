// libFuzzer target: the .npy reader (docs/formats.md, .npy grids). Bad input must be an
// InputError; what it accepts has exactly the bytes its shape needs.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rmpbench;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const NpyArray a = parseNpy(bytes, "fuzz.npy");
    size_t n = a.descr == "<f4" ? 4 : 1;
    for (size_t d : a.shape) n *= d;
    RMPB_CHECK(a.data.size() == n);
  } catch (const InputError&) {
  }
  return 0;
}
