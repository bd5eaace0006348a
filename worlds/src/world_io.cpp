#include "rmpbench/worlds/world_io.h"

#include <cmath>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"

namespace rmpbench {

namespace {

using nlohmann::json;

/// The world file format this code reads and writes (docs/formats.md).
constexpr int kWorldFormatVersion = 1;

std::string axisName(int i) { return std::string(1, "xyz"[i]); }

std::string num(double x) { return json(x).dump(); }

/// Array of three finite numbers, each > 0; errors name the element ("size[1]").
Eigen::Vector3d positiveVec3(const JsonIn& in) {
  if (in.arraySize() != 3) in.fail("expected an array of 3 numbers");
  return Eigen::Vector3d(in.at(size_t{0}).positive(), in.at(1).positive(), in.at(2).positive());
}

CsgNode parseNode(const JsonIn& in, int depth) {
  // Bounds the recursion here and in every tree walk after it (flattening, queries, FCL).
  if (depth > kMaxCsgDepth)
    throw InputError("geometry: CSG nodes nested deeper than " + std::to_string(kMaxCsgDepth) +
                     " levels (docs/formats.md)");
  if (!in.value().is_object())
    in.fail(std::string("expected an object, got ") + in.value().type_name());
  const std::string type = in.at("type").string();
  if (type == "sphere") {
    in.requireObject({"type", "center", "radius"});
    return CsgNode::sphere(in.at("center").vec3(), in.at("radius").positive());
  }
  if (type == "box") {
    in.requireObject({"type", "center", "size"});
    const Eigen::Vector3d c = in.at("center").vec3();
    return CsgNode::box(c, positiveVec3(in.at("size")));
  }
  CsgOp op;
  if (type == "union") {
    op = CsgOp::Union;
  } else if (type == "intersection") {
    op = CsgOp::Intersection;
  } else if (type == "difference") {
    op = CsgOp::Difference;
  } else {
    in.at("type").fail("unknown node type \"" + type +
                       "\" (allowed: sphere, box, union, intersection, difference)");
  }
  in.requireObject({"type", "children"});
  const JsonIn kids = in.at("children");
  const size_t n = kids.arraySize();
  if (n == 0 && op != CsgOp::Union) kids.fail("a " + type + " needs at least one child");
  std::vector<CsgNode> children;
  children.reserve(n);
  for (size_t i = 0; i < n; ++i) children.push_back(parseNode(kids.at(i), depth + 1));
  return CsgNode::combine(op, std::move(children));
}

World parseWorld(const JsonIn& root) {
  root.requireObject({"format_version", "bounds", "walls", "start", "goal", "geometry"});
  if (root.has("format_version")) {
    const JsonIn v = root.at("format_version");
    // Only the integer 1: a file of another version may mean something else by the same keys.
    if (!(v.value().is_number_integer() && v.value() == kWorldFormatVersion))
      v.fail("unsupported world format version " + v.value().dump() + " (this rmpbench reads " +
             std::to_string(kWorldFormatVersion) + ")");
  }
  World w;
  const JsonIn b = root.at("bounds");
  b.requireObject({"min", "max"});
  w.bounds.min = b.at("min").vec3();
  w.bounds.max = b.at("max").vec3();
  for (int i = 0; i < 3; ++i)
    if (!(w.bounds.min[i] < w.bounds.max[i]))
      b.at("max").fail("must exceed bounds.min on every axis (" + axisName(i) + ": max " +
                       num(w.bounds.max[i]) + " <= min " + num(w.bounds.min[i]) + ")");
  if (root.has("walls")) {
    const JsonIn walls = root.at("walls");
    walls.requireObject({"thickness"});
    const JsonIn t = walls.at("thickness");
    w.wall_thickness_m = t.positive();
    const double extent = w.bounds.extent().minCoeff();
    if (!(2.0 * w.wall_thickness_m < extent))
      t.fail("walls too thick for the bounds: 2 * " + num(w.wall_thickness_m) +
             " leaves no interior (smallest extent " + num(extent) + ")");
  }
  for (const char* key : {"start", "goal"}) {
    const JsonIn in = root.at(key);
    const Eigen::Vector3d p = in.vec3();
    if (!w.bounds.contains(p)) in.fail("outside bounds");
    (std::string(key) == "start" ? w.start_m : w.goal_m) = p;
  }
  w.geometry = parseNode(root.at("geometry"), 1);
  return w;
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json nodeToJson(const CsgNode& n) {
  json j;
  switch (n.op) {
    case CsgOp::Sphere:
      j["type"] = "sphere";
      j["center"] = vec(n.center_m);
      j["radius"] = n.radius_m;
      return j;
    case CsgOp::Box:
      j["type"] = "box";
      j["center"] = vec(n.center_m);
      j["size"] = vec(n.size_m);
      return j;
    case CsgOp::Union:
      j["type"] = "union";
      break;
    case CsgOp::Intersection:
      j["type"] = "intersection";
      break;
    case CsgOp::Difference:
      j["type"] = "difference";
      break;
  }
  j["children"] = json::array();
  for (const CsgNode& c : n.children) j["children"].push_back(nodeToJson(c));
  return j;
}

}  // namespace

World worldFromJson(const nlohmann::json& doc, const std::string& source) {
  try {
    return parseWorld(JsonIn(doc, ""));
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

nlohmann::json worldToJson(const World& world) {
  // nlohmann::json keeps object keys sorted and prints doubles in the shortest form that reads
  // back to the same value, so equal worlds give byte-identical text and round trips are exact.
  json j;
  j["format_version"] = kWorldFormatVersion;
  j["bounds"] = {{"min", vec(world.bounds.min)}, {"max", vec(world.bounds.max)}};
  if (world.hasWalls()) j["walls"] = {{"thickness", world.wall_thickness_m}};
  j["start"] = vec(world.start_m);
  j["goal"] = vec(world.goal_m);
  j["geometry"] = nodeToJson(world.geometry);
  return j;
}

World loadWorld(const std::string& path) { return worldFromJson(readJsonFile(path), path); }

void saveWorld(const std::string& path, const World& world) {
  writeFileAtomic(path, worldToJson(world).dump(2) + "\n");
}

}  // namespace rmpbench
