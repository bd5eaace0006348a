#include "rmpbench/worlds/world_io.h"

#include <cmath>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/text.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {

namespace {

using nlohmann::json;

/// The world file formats this code reads (docs/formats.md). Version 1: static worlds; version 2
/// adds `motion` on primitives. Static worlds are written as version 1 (the files of before
/// moving obstacles, byte for byte), worlds with a motion as version 2.
constexpr int kWorldFormatVersion = 1;
constexpr int kWorldFormatVersionMotion = 2;

std::string axisName(int i) { return std::string(1, "xyz"[i]); }

std::string num(double x) { return json(x).dump(); }

/// "(x0, y0, z0) .. (x1, y1, z1) m".
std::string boxText(const Aabb& b) {
  std::string lo = pointText(b.min);
  lo.resize(lo.size() - 2);  // the unit once, at the end
  return lo + " .. " + pointText(b.max);
}

/// Largest magnitude of a length (m), coordinate or speed (m/s) in a world file (our choice,
/// docs/formats.md): far beyond any arena, and small enough that boxes, bounding volumes and
/// motions stay finite (a box of size 1e300 crashed FCL's bounding-volume tree).
constexpr double kMaxMagnitude = 1e6;

/// A finite number (> 0 where `positive`) of magnitude at most kMaxMagnitude.
double bounded(const JsonIn& in, bool positive = false) {
  const double x = positive ? in.positive() : in.number();
  if (std::abs(x) > kMaxMagnitude) in.fail("must be within [-1e6, 1e6], got " + gText(x));
  return x;
}

/// Array of three such numbers; errors name the element ("size[1]").
Eigen::Vector3d boundedVec3(const JsonIn& in, bool positive = false) {
  if (in.arraySize() != 3) in.fail("expected an array of 3 numbers");
  return Eigen::Vector3d(bounded(in.at(size_t{0}), positive), bounded(in.at(1), positive),
                         bounded(in.at(2), positive));
}

/// Array of three finite numbers, each > 0 and at most kMaxMagnitude.
Eigen::Vector3d positiveVec3(const JsonIn& in) { return boundedVec3(in, true); }

/// A motion object (docs/formats.md "Moving primitives").
Motion parseMotion(const JsonIn& in) {
  if (!in.value().is_object())
    in.fail(std::string("expected an object, got ") + in.value().type_name());
  const std::string type = in.at("type").string();
  Motion m;
  if (type == "linear") {
    in.requireObject({"type", "velocity"});
    m = Motion::linear(boundedVec3(in.at("velocity")));
  } else if (type == "back-and-forth") {
    in.requireObject({"type", "displacement", "period", "speed"});
    const Eigen::Vector3d d = boundedVec3(in.at("displacement"));
    if (in.has("period") == in.has("speed"))
      in.fail("give exactly one of \"period\" (s) and \"speed\" (m/s)");
    if (in.has("period")) {
      m = Motion::backAndForth(d, in.at("period").positive());
    } else {
      const double speed = in.at("speed").positive();
      if (!(d.norm() > 0.0)) in.at("displacement").fail("must be non-zero when a speed is given");
      m = Motion::backAndForthAtSpeed(d, speed);
      if (!(std::isfinite(m.period_s) && m.period_s > 0.0))
        in.at("speed").fail("gives no finite positive period");
    }
  } else if (type == "keyframes") {
    in.requireObject({"type", "times", "offsets", "loop"});
    const JsonIn times = in.at("times"), offsets = in.at("offsets");
    const size_t n = times.arraySize();
    if (n == 0) times.fail("needs at least one key");
    if (offsets.arraySize() != n)
      offsets.fail("must have as many entries as times (" + std::to_string(n) + ")");
    std::vector<double> t;
    std::vector<Eigen::Vector3d> o;
    for (size_t i = 0; i < n; ++i) {
      t.push_back(times.at(i).number());
      if (i > 0 && !(t[i] > t[i - 1])) times.at(i).fail("times must be strictly increasing");
      o.push_back(boundedVec3(offsets.at(i)));
    }
    const bool loop = in.has("loop") && in.at("loop").boolean();
    if (loop && n < 2) in.at("loop").fail("a looped track needs at least two keys");
    if (loop && o.front() != o.back())
      in.at("loop").fail("a looped track must end where it starts (offsets[0] == offsets[" +
                         std::to_string(n - 1) + "])");
    m = Motion::keyframes(std::move(t), std::move(o), loop);
  } else {
    in.at("type").fail("unknown motion type \"" + type +
                       "\" (allowed: linear, back-and-forth, keyframes)");
  }
  m.validate(in.path().c_str());
  return m;
}

CsgNode parseNode(const JsonIn& in, bool motion_allowed, bool under_union, int depth) {
  // Bounds the recursion here and in every tree walk after it (flattening, queries, FCL).
  if (depth > kMaxCsgDepth)
    throw InputError("geometry: CSG nodes nested deeper than " + std::to_string(kMaxCsgDepth) +
                     " levels (docs/formats.md)");
  if (!in.value().is_object())
    in.fail(std::string("expected an object, got ") + in.value().type_name());
  const std::string type = in.at("type").string();
  if (type == "sphere" || type == "box") {
    if (in.has("motion")) {
      if (!motion_allowed)
        in.at("motion").fail("needs \"format_version\": " +
                             std::to_string(kWorldFormatVersionMotion));
      if (!under_union)
        in.at("motion").fail(
            "a moving primitive must be reached from the root through unions only (not inside "
            "an intersection or difference)");
    }
    CsgNode n;
    if (type == "sphere") {
      in.requireObject({"type", "center", "radius", "motion"});
      n = CsgNode::sphere(boundedVec3(in.at("center")), bounded(in.at("radius"), true));
    } else {
      in.requireObject({"type", "center", "size", "motion"});
      const Eigen::Vector3d c = boundedVec3(in.at("center"));
      n = CsgNode::box(c, positiveVec3(in.at("size")));
    }
    if (in.has("motion")) n.motion = parseMotion(in.at("motion"));
    return n;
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
  if (n == 0 && op != CsgOp::Union)
    kids.fail((type == "intersection" ? "an " : "a ") + type + " needs at least one child");
  std::vector<CsgNode> children;
  children.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (i % 4096 == 4095) pollReadStop();  // a stop ends the read of a million obstacles too
    children.push_back(
        parseNode(kids.at(i), motion_allowed, under_union && op == CsgOp::Union, depth + 1));
  }
  return CsgNode::combine(op, std::move(children));
}

World parseWorld(const JsonIn& root) {
  if (root.has("planners") && !root.has("geometry"))  // the likeliest mix-up: say what it is
    throw InputError(
        "an experiment file (it has \"planners\"), not a world file; rmpbench run "
        "takes it, an experiment's \"world\" names world files");
  root.requireObject({"format_version", "bounds", "walls", "start", "goal", "geometry"});
  // Absent: the newest version. Only the integers 1 and 2: a file of another version may mean
  // something else by the same keys.
  bool motion_allowed = true;
  if (root.has("format_version")) {
    const JsonIn v = root.at("format_version");
    if (!(v.value().is_number_integer() &&
          (v.value() == kWorldFormatVersion || v.value() == kWorldFormatVersionMotion)))
      v.fail("unsupported world format version " + v.value().dump() + " (this rmpbench reads " +
             std::to_string(kWorldFormatVersion) + " and " +
             std::to_string(kWorldFormatVersionMotion) + ")");
    motion_allowed = v.value() == kWorldFormatVersionMotion;
  }
  World w;
  const JsonIn b = root.at("bounds");
  b.requireObject({"min", "max"});
  w.bounds.min = boundedVec3(b.at("min"));
  w.bounds.max = boundedVec3(b.at("max"));
  for (int i = 0; i < 3; ++i)
    if (!(w.bounds.min[i] < w.bounds.max[i]))
      b.at("max").fail("must exceed bounds.min on every axis (" + axisName(i) + ": max " +
                       num(w.bounds.max[i]) + " <= min " + num(w.bounds.min[i]) + ")");
  if (root.has("walls")) {
    const JsonIn walls = root.at("walls");
    walls.requireObject({"thickness"});
    const JsonIn t = walls.at("thickness");
    w.wall_thickness_m = bounded(t, true);
    const double extent = w.bounds.extent().minCoeff();
    if (!(2.0 * w.wall_thickness_m < extent))
      t.fail("walls too thick for the bounds: 2 * " + num(w.wall_thickness_m) +
             " leaves no interior (smallest extent " + num(extent) + ")");
  }
  for (const char* key : {"start", "goal"}) {
    const JsonIn in = root.at(key);
    const Eigen::Vector3d p = boundedVec3(in);
    if (!w.bounds.contains(p))
      in.fail(pointText(p) + " is outside the bounds " + boxText(w.bounds));
    (std::string(key) == "start" ? w.start_m : w.goal_m) = p;
  }
  w.geometry = parseNode(root.at("geometry"), motion_allowed, true, 1);
  return w;
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json motionToJson(const Motion& m) {
  json j;
  switch (m.kind) {
    case MotionKind::Linear:
      j["type"] = "linear";
      j["velocity"] = vec(m.velocity_mps);
      break;
    case MotionKind::BackAndForth:
      j["type"] = "back-and-forth";
      j["displacement"] = vec(m.displacement_m);
      j["period"] = m.period_s;
      break;
    case MotionKind::Keyframes:
      j["type"] = "keyframes";
      j["times"] = m.times_s;
      j["offsets"] = json::array();
      for (const Eigen::Vector3d& o : m.offsets_m) j["offsets"].push_back(vec(o));
      if (m.loop) j["loop"] = true;
      break;
  }
  return j;
}

json nodeToJson(const CsgNode& n) {
  json j;
  switch (n.op) {
    case CsgOp::Sphere:
      j["type"] = "sphere";
      j["center"] = vec(n.center_m);
      j["radius"] = n.radius_m;
      if (n.motion) j["motion"] = motionToJson(*n.motion);
      return j;
    case CsgOp::Box:
      j["type"] = "box";
      j["center"] = vec(n.center_m);
      j["size"] = vec(n.size_m);
      if (n.motion) j["motion"] = motionToJson(*n.motion);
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
  world.validateMotions();
  j["format_version"] = world.isDynamic() ? kWorldFormatVersionMotion : kWorldFormatVersion;
  j["bounds"] = {{"min", vec(world.bounds.min)}, {"max", vec(world.bounds.max)}};
  if (world.hasWalls()) j["walls"] = {{"thickness", world.wall_thickness_m}};
  j["start"] = vec(world.start_m);
  j["goal"] = vec(world.goal_m);
  j["geometry"] = nodeToJson(world.geometry);
  return j;
}

void movingGeneratorFromJson(const JsonIn& in, GeneratorConfig& g) {
  in.requireObject({"fraction", "motion", "speed_min_mps", "speed_max_mps", "range_m"});
  if (in.has("fraction")) {
    g.moving_fraction = in.at("fraction").nonNegative();
    if (g.moving_fraction > 1.0)
      in.at("fraction").fail("must be in [0, 1], got " + gTextExact(g.moving_fraction));
  }
  if (in.has("motion")) {
    g.moving_motion = in.at("motion").string();
    if (g.moving_motion != "back-and-forth" && g.moving_motion != "linear")
      in.at("motion").fail("unknown motion '" + g.moving_motion +
                           "' (expected back-and-forth|linear)");
  }
  if (in.has("speed_min_mps")) g.moving_speed_min_mps = in.at("speed_min_mps").positive();
  if (in.has("speed_max_mps")) g.moving_speed_max_mps = in.at("speed_max_mps").positive();
  if (!(g.moving_speed_max_mps >= g.moving_speed_min_mps)) {  // both values, the given one first
    const std::string lo = gTextExact(g.moving_speed_min_mps),
                      hi = gTextExact(g.moving_speed_max_mps);
    if (in.has("speed_max_mps"))
      in.at("speed_max_mps")
          .fail(hi + " m/s is below speed_min_mps " + lo + " m/s" +
                (in.has("speed_min_mps") ? "" : " (its default)"));
    in.at("speed_min_mps").fail(lo + " m/s is above speed_max_mps " + hi + " m/s (its default)");
  }
  if (in.has("range_m")) g.moving_range_m = in.at("range_m").positive();
}

nlohmann::json movingGeneratorToJson(const GeneratorConfig& g) {
  return {{"fraction", g.moving_fraction},
          {"motion", g.moving_motion},
          {"speed_min_mps", g.moving_speed_min_mps},
          {"speed_max_mps", g.moving_speed_max_mps},
          {"range_m", g.moving_range_m}};
}

World loadWorld(const std::string& path) { return worldFromJson(readJsonFile(path), path); }

std::string pointText(const Eigen::Vector3d& p) {
  return "(" + gText(p.x()) + ", " + gText(p.y()) + ", " + gText(p.z()) + ") m";
}

void checkEndpoints(const World& world, double robot_radius_m, const std::string& label,
                    const std::string& radius_name, bool radius_first) {
  for (const auto& [what, p] :
       {std::make_pair("start", world.start_m), std::make_pair("goal", world.goal_m)}) {
    const std::string head = label + ": " + what + ": " + pointText(p);
    if (!world.interior().contains(p))
      throw InputError(head + " is outside the arena " + boxText(world.interior()));
    const double clearance = world.signedDistance(p);
    if (clearance <= 0) throw InputError(head + " is inside an obstacle");
    // Clear of every obstacle, but the robot's sphere would touch one: the judge sweeps the
    // sphere, so the trial would start (or end) in collision.
    if (clearance <= robot_radius_m)
      throw InputError((radius_first ? radius_name + ": " + head + " is within "
                                     : head + " is within " + radius_name + " ") +
                       gText(robot_radius_m) + " m of an obstacle (clearance " + gText(clearance) +
                       " m)");
  }
}

void saveWorld(const std::string& path, const World& world) {
  writeFileAtomic(path, worldToJson(world).dump(2) + "\n");
}

}  // namespace rmpbench
