#include "rmpbench/collision/fcl_checker.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/motion/translation_motion.h>
#include <fcl/narrowphase/continuous_collision.h>
#include <algorithm>
#include <vector>

#include "rmpbench/core/error.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

namespace {

fcl::Transform3d translation(const Eigen::Vector3d& p_m) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = p_m;
  return tf;
}

std::unique_ptr<fcl::CollisionObjectd> makeBox(const Eigen::Vector3d& lo_m,
                                               const Eigen::Vector3d& hi_m) {
  return std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(hi_m - lo_m),
                                                 translation(0.5 * (lo_m + hi_m)));
}

/// Extra motion bound, as a fraction of the speed, added to FCL's translation bound v·n.
///
/// Why: FCL 0.7's shape–shape conservative advancement takes the step d / (v·n), where n joins
/// the closest points. On a linear approach (a box face, a sphere hit head-on) that step lands
/// exactly on the contact; the closest points then coincide, n becomes 0, the bound 0 <= d, and
/// FCL jumps to the end of the motion reporting "no contact" — it missed about 6 % of the
/// colliding random segments of tests/collision. With the slack the step undershoots (the bound
/// only grows, so advancement stays safe), a vanishing n still leaves a positive bound, and a
/// touching configuration ends the advancement as a contact. Cost: one or two extra iterations.
constexpr double kBoundSlack = 1e-3;

/// Robot translation whose motion bound carries kBoundSlack (see above).
class SlackTranslationMotion final : public fcl::TranslationMotiond {
 public:
  SlackTranslationMotion(const fcl::Transform3d& begin, const fcl::Transform3d& end)
      : fcl::TranslationMotiond(begin, end), slack_(kBoundSlack * getVelocity().norm()) {}
  double computeMotionBound(const fcl::BVMotionBoundVisitor<double>& visitor) const override {
    return fcl::TranslationMotiond::computeMotionBound(visitor) + slack_;
  }

 private:
  double slack_;
};

/// Per-query state handed to the broadphase callback (lives on the caller's stack).
struct SweepQuery {
  const fcl::CollisionObjectd* query = nullptr;  ///< the swept-AABB object
  const fcl::Sphered* robot = nullptr;
  fcl::Transform3d tf_begin, tf_end;
  fcl::ContinuousCollisionRequestd request;
  bool hit = false;
};

/// Broadphase callback: exact continuous test of the robot sweep against one candidate.
bool sweepCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto& q = *static_cast<SweepQuery*>(data);
  const fcl::CollisionObjectd* obstacle = (o1 == q.query) ? o2 : o1;
  const fcl::Transform3d& tf = obstacle->getTransform();
  // Motions are per call: FCL integrates them in place.
  const SlackTranslationMotion robot_motion(q.tf_begin, q.tf_end);
  const fcl::TranslationMotiond obstacle_motion(tf, tf);
  fcl::ContinuousCollisionResultd result;
  const double toc =
      fcl::continuousCollide<double>(q.robot, &robot_motion, obstacle->collisionGeometry().get(),
                                     &obstacle_motion, q.request, result);
  RMPB_CHECK(toc >= 0.0);  // -1 = pair type unsupported by conservative advancement
  q.hit = result.is_collide;
  return q.hit;  // true stops the traversal
}

/// Times splitting [t0, t1] into pieces on which `motion` is linear (t0 alone when t1 <= t0).
void pieceTimes(const Motion& motion, double t0_s, double t1_s, std::vector<double>& times) {
  times.clear();
  times.push_back(t0_s);
  if (!(t1_s > t0_s)) return;
  motion.breakpoints(t0_s, t1_s, times);
  times.push_back(t1_s);
}

}  // namespace

/// A moving primitive: its shape, written centre, half extents (culling) and motion.
struct MovingFclObject {
  std::shared_ptr<fcl::CollisionGeometryd> shape;
  Eigen::Vector3d centre_m, half_m;
  Motion motion;
};

struct FclChecker::Impl {
  Aabb bounds;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<MovingFclObject> moving;  ///< not in the manager: tested per step (see header)
  fcl::DynamicAABBTreeCollisionManagerd manager;

  void addPrimitives(const CsgNode& node) {
    if (node.isPrimitive() && node.motion) {
      MovingFclObject m;
      if (node.op == CsgOp::Sphere) {
        m.shape = std::make_shared<fcl::Sphered>(node.radius_m);
        m.half_m = Eigen::Vector3d::Constant(node.radius_m);
      } else {
        m.shape = std::make_shared<fcl::Boxd>(node.size_m);
        m.half_m = 0.5 * node.size_m;
      }
      m.centre_m = node.center_m;
      m.motion = *node.motion;
      moving.push_back(std::move(m));
      return;
    }
    switch (node.op) {
      case CsgOp::Sphere:
        objects.push_back(std::make_unique<fcl::CollisionObjectd>(
            std::make_shared<fcl::Sphered>(node.radius_m), translation(node.center_m)));
        break;
      case CsgOp::Box:
        objects.push_back(std::make_unique<fcl::CollisionObjectd>(
            std::make_shared<fcl::Boxd>(node.size_m), translation(node.center_m)));
        break;
      case CsgOp::Union:
        for (const auto& child : node.children) addPrimitives(child);
        break;
      case CsgOp::Intersection:
      case CsgOp::Difference:
        RMPB_CHECK(false);  // rejected by the constructor
    }
  }

  /// Six slabs: from `thickness` inside the bounds to `margin` outside, spanning every other axis
  /// with the same margin, so that "outside the bounds" is solid to any robot sphere whose centre
  /// is inside them (the inner face is what a sweep meets first; the margin only has to be > 0).
  void addWalls(double thickness_m) {
    const double margin_m = bounds.extent().maxCoeff() + 1.0;
    const Eigen::Vector3d lo = bounds.min.array() - margin_m;
    const Eigen::Vector3d hi = bounds.max.array() + margin_m;
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d slab_lo = lo, slab_hi = hi;
      slab_hi[axis] = bounds.min[axis] + thickness_m;
      objects.push_back(makeBox(slab_lo, slab_hi));
      slab_lo = lo;
      slab_hi = hi;
      slab_lo[axis] = bounds.max[axis] - thickness_m;
      objects.push_back(makeBox(slab_lo, slab_hi));
    }
  }
};

FclChecker::FclChecker(const World& world) {
  if (!world.geometry.isUnionOfPrimitives())
    throw InputError(
        "collision checker 'fcl' needs a world whose geometry is a union of spheres and boxes; "
        "this one has intersection/difference nodes (use 'analytic' or 'auto')");
  world.validateMotions();
  auto impl = std::make_unique<Impl>();
  impl->bounds = world.bounds;
  impl->addPrimitives(world.geometry);
  impl->addWalls(std::max(0.0, world.wall_thickness_m));
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(impl->objects.size());
  for (auto& o : impl->objects) raw.push_back(o.get());
  impl->manager.registerObjects(raw);  // bottom-up build of a balanced tree
  impl->manager.setup();
  impl_ = std::move(impl);
}

FclChecker::~FclChecker() = default;

std::size_t FclChecker::objectCount() const { return impl_->objects.size(); }

bool FclChecker::segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 double robot_radius_m) const {
  if (!impl_->moving.empty()) return segmentCollidesDuring(a, b, 0.0, 0.0, robot_radius_m);
  return staticCollides(a, b, robot_radius_m);
}

bool FclChecker::segmentCollidesDuring(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       double t0_s, double t1_s, double robot_radius_m) const {
  if (staticCollides(a, b, robot_radius_m)) return true;
  if (impl_->moving.empty()) return false;
  const double radius_m = std::max(robot_radius_m, kPointRobotRadius_m);
  const fcl::Sphered robot(radius_m);
  fcl::ContinuousCollisionRequestd request;
  request.ccd_motion_type = fcl::CCDM_TRANS;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.ccd_solver_type = fcl::CCDC_CONSERVATIVE_ADVANCEMENT;
  request.toc_err = kTimeTolerance;
  const double span = t1_s - t0_s;
  auto robotAt = [&](double t) -> Eigen::Vector3d {
    return span > 0.0 ? Eigen::Vector3d(a + ((t - t0_s) / span) * (b - a)) : a;
  };
  thread_local std::vector<double> times;
  for (const MovingFclObject& m : impl_->moving) {
    pieceTimes(m.motion, t0_s, t1_s, times);
    const bool frozen = times.size() == 1;
    for (size_t i = 0; i + (frozen ? 0 : 1) < times.size(); ++i) {
      const double ta = times[i], tb = frozen ? times[i] : times[i + 1];
      const Eigen::Vector3d ra = robotAt(ta),
                            rb = frozen ? b : (i + 2 == times.size() ? b : robotAt(tb));
      const Eigen::Vector3d oa = m.centre_m + m.motion.offset(ta);
      const Eigen::Vector3d ob = m.centre_m + m.motion.offset(tb);
      // Cull: the relative segment's box misses the primitive's box grown by the radius.
      const Eigen::Vector3d qa = ra - oa + m.centre_m, qb = rb - ob + m.centre_m;
      const Eigen::Vector3d grow = m.half_m.array() + radius_m + 1e-9;
      if ((qa.cwiseMax(qb).array() < (m.centre_m - grow).array()).any() ||
          (qa.cwiseMin(qb).array() > (m.centre_m + grow).array()).any())
        continue;
      const SlackTranslationMotion robot_motion(translation(ra), translation(rb));
      const fcl::TranslationMotiond obstacle_motion(translation(oa), translation(ob));
      fcl::ContinuousCollisionResultd result;
      const double toc = fcl::continuousCollide<double>(&robot, &robot_motion, m.shape.get(),
                                                        &obstacle_motion, request, result);
      RMPB_CHECK(toc >= 0.0);
      if (result.is_collide) return true;
    }
  }
  return false;
}

bool FclChecker::staticCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                double robot_radius_m) const {
  // Outside the bounds is occupied; the segment between two inside points stays inside (convex).
  if (!impl_->bounds.contains(a) || !impl_->bounds.contains(b)) return true;
  const double radius_m = std::max(robot_radius_m, kPointRobotRadius_m);
  const fcl::Sphered robot(radius_m);

  // Broadphase query object: a box exactly covering the swept sphere's AABB.
  const Eigen::Vector3d lo = a.cwiseMin(b).array() - radius_m;
  const Eigen::Vector3d hi = a.cwiseMax(b).array() + radius_m;
  fcl::CollisionObjectd query(std::make_shared<fcl::Boxd>(hi - lo), translation(0.5 * (lo + hi)));

  SweepQuery q;
  q.query = &query;
  q.robot = &robot;
  q.tf_begin = translation(a);
  q.tf_end = translation(b);
  q.request.ccd_motion_type = fcl::CCDM_TRANS;
  q.request.gjk_solver_type = fcl::GST_LIBCCD;
  q.request.ccd_solver_type = fcl::CCDC_CONSERVATIVE_ADVANCEMENT;
  q.request.toc_err = kTimeTolerance;
  impl_->manager.collide(&query, &q, sweepCallback);
  return q.hit;
}

}  // namespace rmpbench
