#include "rmpbench/worlds/generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/text.h"
#include "rmpbench/worlds/rng.h"

namespace rmpbench {

namespace {

/// Redraws of one size draw before the config is declared unusable.
constexpr int kMaxSizeRedraws = 1000;

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw GeneratorError(field, what);
}

/// A value in a message: the %g style of the other messages, exact (a value next to its bound
/// never prints as the bound: 1000000.5, not 1e+06).
std::string num(double x) { return gTextExact(x); }

void requireFinite(const std::string& field, double x) {
  if (!std::isfinite(x)) bad(field, "must be finite, got " + num(x));
}
void requirePositive(const std::string& field, double x) {
  requireFinite(field, x);
  if (!(x > 0.0)) bad(field, "must be > 0, got " + num(x));
}
void requireNonNegative(const std::string& field, double x) {
  requireFinite(field, x);
  if (!(x >= 0.0)) bad(field, "must be >= 0, got " + num(x));
}
void requireProbability(const std::string& field, double x) {
  requireFinite(field, x);
  if (!(x >= 0.0 && x <= 1.0)) bad(field, "must be in [0, 1], got " + num(x));
}

/// An upper bound on the largest distance a point of the bounds has from both start and goal: no
/// obstacle's surface can keep a keepout at or above it from both. The distance is 1-Lipschitz,
/// so its maximum on a grid of 101 points per axis plus half a cell's diagonal bounds it; rounded
/// up to 0.1 m. For the message of a generation that cannot place its obstacles only.
double farthestFromEndpoints(const GeneratorConfig& c) {
  constexpr int kSteps = 100;
  double best = 0;
  const Eigen::Vector3d e = c.bounds.extent();
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; j <= kSteps; ++j)
      for (int k = 0; k <= kSteps; ++k) {
        const Eigen::Vector3d p =
            c.bounds.min + Eigen::Vector3d(e.x() * i, e.y() * j, e.z() * k) / kSteps;
        best = std::max(best, std::min((p - c.start_m).norm(), (p - c.goal_m).norm()));
      }
  return std::ceil((best + 0.5 * e.norm() / kSteps) * 10.0) / 10.0;
}

void validate(const GeneratorConfig& c) {
  if (c.kind != "reference" && c.kind != "csg")
    bad("kind", "unknown generator \"" + c.kind + "\" (allowed: reference, csg)");
  if (c.obstacles < 0) bad("obstacles", "must be >= 0, got " + std::to_string(c.obstacles));
  if (!c.bounds.min.allFinite() || !c.bounds.max.allFinite()) bad("bounds", "must be finite");
  for (int i = 0; i < 3; ++i)
    if (!(c.bounds.min[i] < c.bounds.max[i])) bad("bounds", "max must exceed min on every axis");
  requireNonNegative("wall_thickness_m", c.wall_thickness_m);
  if (!(2.0 * c.wall_thickness_m < c.bounds.extent().minCoeff())) {
    std::ostringstream m;  // %g
    m << c.wall_thickness_m << " m walls leave no room: must be < "
      << c.bounds.extent().minCoeff() / 2 << " m (half the shortest side of the bounds, "
      << c.bounds.extent().minCoeff() << " m)";
    bad("wall_thickness_m", m.str());
  }
  if (!c.start_m.allFinite() || !c.bounds.contains(c.start_m))
    bad("start_m", "must be finite and inside the bounds");
  if (!c.goal_m.allFinite() || !c.bounds.contains(c.goal_m))
    bad("goal_m", "must be finite and inside the bounds");
  requireProbability("p_sphere", c.p_sphere);
  requirePositive("sphere_radius_mean_m", c.sphere_radius_mean_m);
  requireNonNegative("sphere_radius_std_m", c.sphere_radius_std_m);
  requirePositive("box_side_mean_m", c.box_side_mean_m);
  requireNonNegative("box_side_std_m", c.box_side_std_m);
  requirePositive("min_size_m", c.min_size_m);
  requireNonNegative("keepout_m", c.keepout_m);
  requireProbability("p_csg", c.p_csg);
  requireProbability("moving_fraction", c.moving_fraction);
  if (c.moving_motion != "back-and-forth" && c.moving_motion != "linear")
    bad("moving_motion",
        "unknown motion \"" + c.moving_motion + "\" (allowed: back-and-forth, linear)");
  requirePositive("moving_speed_min_mps", c.moving_speed_min_mps);
  requirePositive("moving_speed_max_mps", c.moving_speed_max_mps);
  if (!(c.moving_speed_max_mps >= c.moving_speed_min_mps))
    bad("moving_speed_max_mps", num(c.moving_speed_max_mps) +
                                    " m/s is below moving_speed_min_mps " +
                                    num(c.moving_speed_min_mps) + " m/s");
  requirePositive("moving_range_m", c.moving_range_m);
  // The world-file bound on speeds and lengths (docs/formats.md): a world written here reads back.
  for (const auto& [field, x] : {std::make_pair("moving_speed_max_mps", c.moving_speed_max_mps),
                                 std::make_pair("moving_range_m", c.moving_range_m)})
    if (x > 1e6) bad(field, "must be <= 1e6, got " + num(x));
}

/// A uniformly random unit vector (normalized Gaussian triple; redrawn if tiny).
Eigen::Vector3d randomDirection(Rng& rng) {
  for (;;) {
    const Eigen::Vector3d d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
    const double n = d.norm();
    if (n > 1e-6) return d / n;
  }
}

/// Smallest signed distance from p to the primitive swept along offset s·delta, s in [0, 1]:
/// sampled, minus the sampling gap (the distance is 1-Lipschitz in the offset): a lower bound.
double sweptDistance(const CsgNode& prim, const Eigen::Vector3d& delta, const Eigen::Vector3d& p) {
  constexpr int kSamples = 64;
  double best = prim.signedDistance(p);
  for (int k = 1; k <= kSamples; ++k)
    best = std::min(best, prim.signedDistance(p - (static_cast<double>(k) / kSamples) * delta));
  return best - delta.norm() / (2.0 * kSamples);
}

/// Gives round(moving_fraction × primitives) of the primitive obstacles a motion, drawn from the
/// moving stream. Order: choose the obstacles (partial Fisher–Yates over the primitive indices),
/// then per chosen obstacle in that order: speed, direction; back-and-forth tracks that would
/// pass within keepout_m of start or goal are redrawn (direction) up to 100 times, then the
/// obstacle stays static. Linear motions are not kept out (they cross the arena eventually).
int addMotions(const GeneratorConfig& c, std::vector<CsgNode>& obstacles) {
  std::vector<size_t> prims;
  for (size_t i = 0; i < obstacles.size(); ++i)
    if (obstacles[i].isPrimitive()) prims.push_back(i);
  const int count =
      static_cast<int>(std::floor(c.moving_fraction * static_cast<double>(prims.size()) + 0.5));
  Rng rng(Rng::derive(c.seed, kMovingStream));
  int moving = 0;
  for (int k = 0; k < count; ++k) {
    const size_t j = k + static_cast<size_t>(rng.below(prims.size() - k));
    std::swap(prims[k], prims[j]);
    CsgNode& node = obstacles[prims[k]];
    const double speed = rng.uniform(c.moving_speed_min_mps, c.moving_speed_max_mps);
    if (c.moving_motion == "linear") {
      node.motion = Motion::linear(speed * randomDirection(rng));
      ++moving;
      continue;
    }
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Eigen::Vector3d delta = c.moving_range_m * randomDirection(rng);
      if (sweptDistance(node, delta, c.start_m) < c.keepout_m ||
          sweptDistance(node, delta, c.goal_m) < c.keepout_m)
        continue;
      node.motion = Motion::backAndForthAtSpeed(delta, speed);
      ++moving;
      break;
    }
  }
  return moving;
}

class Drawer {
 public:
  explicit Drawer(const GeneratorConfig& c) : c_(c), rng_(c.seed) {}
  Rng& rng() { return rng_; }

  /// N(mean, std) redrawn until >= min_size_m.
  double size(double mean, double stddev, const char* field) {
    for (int i = 0; i < kMaxSizeRedraws; ++i) {
      const double x = rng_.normal(mean, stddev);
      if (x >= c_.min_size_m) return x;
    }
    bad(field, "draws almost never reach min_size_m (" + num(c_.min_size_m) + ")");
  }
  Eigen::Vector3d centre() {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) p[i] = rng_.uniform(c_.bounds.min[i], c_.bounds.max[i]);
    return p;
  }
  /// A sphere or box (p_sphere) around `centre`, sizes scaled by `scale`.
  CsgNode primitive(const Eigen::Vector3d& centre, double scale) {
    if (rng_.uniform() < c_.p_sphere)
      return CsgNode::sphere(
          centre, scale * size(c_.sphere_radius_mean_m, c_.sphere_radius_std_m, "sphere_radius"));
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i)
      s[i] = scale * size(c_.box_side_mean_m, c_.box_side_std_m, "box_side");
    return CsgNode::box(centre, s);
  }
  /// Half extents of a primitive's bounds.
  static Eigen::Vector3d halfExtent(const CsgNode& n) {
    return n.op == CsgOp::Sphere ? Eigen::Vector3d::Constant(n.radius_m)
                                 : Eigen::Vector3d(0.5 * n.size_m);
  }

  /// A random intersection or difference of 2-3 primitives around one centre.
  CsgNode csgNode() {
    const Eigen::Vector3d c = centre();
    CsgNode base = primitive(c, 1.0);
    const Eigen::Vector3d h = halfExtent(base);
    const int extra = 1 + static_cast<int>(rng_.below(2));
    const bool difference = rng_.uniform() < 0.5;
    std::vector<CsgNode> kids{base};
    for (int k = 0; k < extra; ++k) {
      Eigen::Vector3d off;
      if (difference) {
        // Carvers centred anywhere in the base's bounds, 0.6x size: notches, dents and holes.
        for (int i = 0; i < 3; ++i) off[i] = rng_.uniform(-h[i], h[i]);
        kids.push_back(primitive(c + off, 0.6));
      } else {
        // Overlapping partners close to the centre: lenses, rounded boxes, wedges.
        for (int i = 0; i < 3; ++i) off[i] = rng_.uniform(-0.3 * h[i], 0.3 * h[i]);
        kids.push_back(primitive(c + off, 1.0));
      }
    }
    return CsgNode::combine(difference ? CsgOp::Difference : CsgOp::Intersection, std::move(kids));
  }

 private:
  const GeneratorConfig& c_;
  Rng rng_;
};

/// Cheap non-emptiness evidence: some axis line through the base centre crosses the node.
bool looksNonEmpty(const CsgNode& n) {
  const Eigen::Vector3d c = n.children.front().center_m;
  const double big = 1e3;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(i);
    if (!n.rayIntervals(c - big * d, d, 2 * big).empty()) return true;
  }
  return false;
}

}  // namespace

void checkGeneratorConfig(const GeneratorConfig& config) { validate(config); }

World generateWorld(const GeneratorConfig& config) { return generateWorld(config, nullptr); }

World generateWorld(const GeneratorConfig& config, GeneratorStats* stats) {
  validate(config);
  GeneratorStats st;
  Drawer draw(config);
  const bool csg = config.kind == "csg";
  const long long max_attempts = 1000LL * config.obstacles + 10000;
  std::vector<CsgNode> obstacles;
  obstacles.reserve(static_cast<size_t>(config.obstacles));
  long long attempts = 0;
  // Draw order per obstacle (part of the world format's reproducibility): [csg: uniform], then
  // for a plain obstacle centre xyz, type uniform, sizes; rejected draws are simply discarded.
  while (static_cast<int>(obstacles.size()) < config.obstacles) {
    if (++attempts > max_attempts) {
      const double room = farthestFromEndpoints(config);
      std::ostringstream m;  // %g
      m << "cannot place " << counted(config.obstacles, "obstacle") << ": " << obstacles.size()
        << " accepted after " << max_attempts << " attempts; each must keep " << config.keepout_m
        << " m from start and goal, and no point of the bounds is more than " << room
        << " m from both";
      if (config.keepout_m >= room)
        m << " (keepout_m must be < " << room << " m)";
      else
        m << " (a smaller keepout_m or fewer obstacles)";
      bad("keepout_m", m.str());
    }
    const bool make_csg = csg && draw.rng().uniform() < config.p_csg;
    CsgNode node = make_csg ? draw.csgNode() : draw.primitive(draw.centre(), 1.0);
    // Keep-out on the whole node; for CSG nodes signedDistance is a lower bound (conservative).
    if (node.signedDistance(config.start_m) < config.keepout_m ||
        node.signedDistance(config.goal_m) < config.keepout_m ||
        (make_csg && !looksNonEmpty(node))) {
      ++st.rejected;
      continue;
    }
    if (make_csg) {
      ++st.csg_nodes;
    } else if (node.op == CsgOp::Sphere) {
      ++st.spheres;
    } else {
      ++st.boxes;
    }
    obstacles.push_back(std::move(node));
  }
  if (config.moving_fraction > 0.0) st.moving = addMotions(config, obstacles);
  World w;
  w.bounds = config.bounds;
  w.wall_thickness_m = config.wall_thickness_m;
  w.start_m = config.start_m;
  w.goal_m = config.goal_m;
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(obstacles));
  if (stats) *stats = st;
  return w;
}

}  // namespace rmpbench
