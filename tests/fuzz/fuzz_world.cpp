// libFuzzer target: the world-file reader (docs/formats.md, world file) and what a reader does
// next with a world: queries, the canonical JSON round trip and a small voxel map. Bad input must
// be an InputError; anything else (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/world_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rmpbench;
  const std::string text(reinterpret_cast<const char*>(data), size);
  World world;
  try {
    world = worldFromJson(parseJson(text, "fuzz.json"), "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  (void)world.isOccupied(world.start_m);
  (void)world.isOccupied(world.goal_m);
  // Writing and reading back gives the same world (byte-identical canonical JSON).
  const nlohmann::json j = worldToJson(world);
  RMPB_CHECK(worldToJson(worldFromJson(parseJson(j.dump(), "round trip"), "round trip")) == j);
  // A map of at most ~16^3 voxels: rasterization and EDT over whatever geometry was read.
  MapOptions mo;
  mo.voxel_size_m = world.bounds.extent().maxCoeff() / 16.0;
  mo.threads = 1;
  try {
    (void)buildMap(world, mo);
  } catch (const InputError&) {
  }
  return 0;
}
