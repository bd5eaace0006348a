// World JSON: round trips, canonical output, and one test per validation error, each checking
// that the message starts with the source name and the JSON path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench {
namespace {

using nlohmann::json;

const char* kSpecExample = R"({"bounds": {"min": [0, 0, 0], "max": [10.4, 10.4, 10.4]},
 "walls": {"thickness": 0.2},
 "start": [1, 1, 1], "goal": [9, 9, 9],
 "geometry": {"type": "union", "children": [
   {"type": "sphere", "center": [5, 5, 5], "radius": 1.0},
   {"type": "box", "center": [6.5, 5, 5], "size": [1, 2, 2]},
   {"type": "difference", "children": [{"type": "box", "center": [3, 7, 5], "size": [2, 2, 2]},
                                       {"type": "sphere", "center": [3, 7, 6], "radius": 0.8}]}]}})";

json spec() { return json::parse(kSpecExample); }

/// The InputError message of parsing `doc` as "w.json".
std::string errorOf(const json& doc) {
  try {
    worldFromJson(doc, "w.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

#define EXPECT_STARTS_WITH(s, prefix) EXPECT_TRUE(startsWith(s, prefix)) << "message: " << (s)

TEST(WorldIo, ParsesTheSpecExample) {
  const World w = worldFromJson(spec(), "spec");
  EXPECT_EQ(w.bounds.max, Eigen::Vector3d(10.4, 10.4, 10.4));
  EXPECT_DOUBLE_EQ(w.wall_thickness_m, 0.2);
  EXPECT_EQ(w.start_m, Eigen::Vector3d(1, 1, 1));
  ASSERT_EQ(w.geometry.children.size(), 3u);
  EXPECT_EQ(w.geometry.children[2].op, CsgOp::Difference);
  EXPECT_EQ(w.geometry.primitiveCount(), 4u);
  EXPECT_TRUE(w.isOccupied(Eigen::Vector3d(5, 5, 5)));
  EXPECT_TRUE(w.isOccupied(Eigen::Vector3d(3, 7, 4.5)));
  EXPECT_FALSE(w.isOccupied(Eigen::Vector3d(3, 7, 5.9)));  // carved
}

TEST(WorldIo, RoundTripIsExactAndCanonical) {
  GeneratorConfig c;
  c.kind = "csg";
  c.obstacles = 40;
  c.seed = 99;
  c.p_csg = 0.5;
  const World w = generateWorld(c);
  const std::string text = worldToJson(w).dump(2);
  const World back = worldFromJson(json::parse(text), "rt");
  EXPECT_EQ(worldToJson(back).dump(2), text);
  // Values survive bit-exactly (shortest round-trip number printing).
  ASSERT_EQ(back.geometry.children.size(), w.geometry.children.size());
  for (size_t i = 0; i < w.geometry.children.size(); ++i) {
    const CsgNode& a = w.geometry.children[i];
    const CsgNode& b = back.geometry.children[i];
    ASSERT_EQ(a.op, b.op);
    if (a.isPrimitive()) {
      EXPECT_EQ(a.center_m, b.center_m);
      EXPECT_EQ(a.radius_m, b.radius_m);
      EXPECT_EQ(a.size_m, b.size_m);
    } else {
      EXPECT_EQ(a.primitiveCount(), b.primitiveCount());
    }
  }
  const std::string path = tempPath("roundtrip.json");
  saveWorld(path, w);
  EXPECT_EQ(readFile(path), text + "\n");
  EXPECT_EQ(worldToJson(loadWorld(path)).dump(2), text);
}

TEST(WorldIo, FormatVersionIsWrittenAndOptionalOnInput) {
  // Written: every saved world says which format it is in (mutant: the writer drops the key).
  const World w = worldFromJson(spec(), "w");
  const json out = worldToJson(w);
  ASSERT_TRUE(out.contains("format_version"));
  EXPECT_EQ(out["format_version"], 1);
  EXPECT_TRUE(out["format_version"].is_number_integer());
  // Read: absent (files written before the field existed) and 1 give the same world.
  json with = spec();
  with["format_version"] = 1;
  EXPECT_EQ(worldToJson(worldFromJson(with, "w")).dump(), out.dump());
  EXPECT_EQ(worldToJson(worldFromJson(out, "w")).dump(), out.dump());
}

TEST(WorldIoErrors, OtherFormatVersions) {
  // Mutants: a reader that ignores the key, or accepts any number / the float 1.0.
  // Version 2 (moving primitives, test_motion.cpp) is read too.
  for (const json& v : {json(3), json(0), json(-1), json(1.0), json(2.0), json(1.5), json("1"),
                        json(nullptr), json::array({1})}) {
    json doc = spec();
    doc["format_version"] = v;
    EXPECT_EQ(errorOf(doc), "w.json: format_version: unsupported world format version " + v.dump() +
                                " (this rmpbench reads 1 and 2)");
  }
}

TEST(WorldIo, NoWallsRoundTrip) {
  json doc = spec();
  doc.erase("walls");
  const World w = worldFromJson(doc, "w");
  EXPECT_FALSE(w.hasWalls());
  EXPECT_FALSE(worldToJson(w).contains("walls"));
  EXPECT_FALSE(worldFromJson(worldToJson(w), "w").hasWalls());
}

TEST(WorldIo, EmptyUnionIsAllowed) {
  json doc = spec();
  doc["geometry"]["children"] = json::array();
  EXPECT_EQ(worldFromJson(doc, "w").geometry.primitiveCount(), 0u);
}

TEST(WorldIoErrors, UnknownKeyAtRoot) {
  json doc = spec();
  doc["colour"] = "red";
  EXPECT_STARTS_WITH(errorOf(doc), "w.json: colour: unknown key");
}

TEST(WorldIoErrors, UnknownKeyInNode) {
  json doc = spec();
  doc["geometry"]["children"][1]["rotation"] = 0.5;
  EXPECT_STARTS_WITH(errorOf(doc), "w.json: geometry.children[1].rotation: unknown key");
}

TEST(WorldIoErrors, WrongType) {
  json doc = spec();
  doc["geometry"]["children"][0]["radius"] = "big";
  EXPECT_STARTS_WITH(errorOf(doc), "w.json: geometry.children[0].radius: expected a number");
  json doc2 = spec();
  doc2["start"] = {1, 2};
  EXPECT_STARTS_WITH(errorOf(doc2), "w.json: start: expected an array of 3 numbers");
  json doc3 = spec();
  doc3["geometry"]["children"] = 3;
  EXPECT_STARTS_WITH(errorOf(doc3), "w.json: geometry.children: expected an array");
}

TEST(WorldIoErrors, NonFinite) {
  json doc = spec();
  doc["geometry"]["children"][0]["center"][1] = std::nan("");
  EXPECT_STARTS_WITH(errorOf(doc),
                     "w.json: geometry.children[0].center[1]: expected a finite number");
  json doc2 = spec();
  doc2["walls"]["thickness"] = INFINITY;
  EXPECT_STARTS_WITH(errorOf(doc2), "w.json: walls.thickness: expected a finite number");
}

TEST(WorldIoErrors, NonPositiveRadius) {
  json doc = spec();
  doc["geometry"]["children"][2]["children"][1]["radius"] = -1;
  EXPECT_EQ(errorOf(doc), "w.json: geometry.children[2].children[1].radius: must be > 0, got -1");
  json doc2 = spec();
  doc2["geometry"]["children"][2] =
      json::parse(R"({"type": "sphere", "center": [1, 2, 3], "radius": -1})");
  EXPECT_EQ(errorOf(doc2), "w.json: geometry.children[2].radius: must be > 0, got -1");
}

TEST(WorldIoErrors, NonPositiveBoxSize) {
  json doc = spec();
  doc["geometry"]["children"][1]["size"][1] = 0;
  EXPECT_EQ(errorOf(doc), "w.json: geometry.children[1].size[1]: must be > 0, got 0");
}

TEST(WorldIoErrors, InvertedAndDegenerateBounds) {
  json doc = spec();
  doc["bounds"]["max"][2] = -1.0;
  EXPECT_STARTS_WITH(errorOf(doc), "w.json: bounds.max: must exceed bounds.min");
  json doc2 = spec();
  doc2["bounds"]["max"][0] = 0;
  EXPECT_STARTS_WITH(errorOf(doc2), "w.json: bounds.max: must exceed bounds.min");
}

TEST(WorldIoErrors, WallsNonPositiveOrTooThick) {
  json doc = spec();
  doc["walls"]["thickness"] = 0;
  EXPECT_EQ(errorOf(doc), "w.json: walls.thickness: must be > 0, got 0");
  doc["walls"]["thickness"] = 5.2;
  EXPECT_STARTS_WITH(errorOf(doc), "w.json: walls.thickness: walls too thick");
}

TEST(WorldIoErrors, StartOrGoalOutsideBounds) {
  json doc = spec();
  doc["goal"] = {9, 9, 11};
  EXPECT_EQ(errorOf(doc),
            "w.json: goal: (9, 9, 11) m is outside the bounds (0, 0, 0) .. (10.4, 10.4, 10.4) m");
}

TEST(WorldIoErrors, MissingKeyAndUnknownType) {
  json doc = spec();
  doc.erase("geometry");
  EXPECT_EQ(errorOf(doc), "w.json: geometry: missing required key");
  json doc2 = spec();
  doc2["geometry"]["children"][0]["type"] = "cone";
  EXPECT_STARTS_WITH(errorOf(doc2), "w.json: geometry.children[0].type: unknown node type");
  json doc3 = spec();
  doc3["geometry"]["children"][2]["children"] = json::array();
  EXPECT_STARTS_WITH(errorOf(doc3), "w.json: geometry.children[2].children: a difference needs");
}

TEST(WorldIoErrors, MalformedJsonText) {
  const std::string path = tempPath("malformed.json");
  std::ofstream(path) << "{\"bounds\": {\"min\": [0, 0,";
  try {
    loadWorld(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STARTS_WITH(std::string(e.what()), path + ": bounds.min: malformed JSON at line 1");
  }
}

TEST(WorldIoErrors, MissingFile) {
  const std::string path = tempPath("does_not_exist.json");
  try {
    loadWorld(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STARTS_WITH(std::string(e.what()), path + ": cannot open file");
  }
}

TEST(WorldIoErrors, ErrorInFileNamesFileAndPath) {
  const std::string path = tempPath("bad_radius.json");
  json doc = spec();
  doc["geometry"]["children"][0]["radius"] = -2.5;
  std::ofstream(path) << doc.dump();
  try {
    loadWorld(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": geometry.children[0].radius: must be > 0, got -2.5");
  }
}

}  // namespace
}  // namespace rmpbench
