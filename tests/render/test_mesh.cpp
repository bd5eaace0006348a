// Meshes: primitive tessellation, CSG booleans (CGAL) and the grid fallback against analytic
// volumes (divergence theorem) and closedness.
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/core/error.h"
#include "rmpbench/render/csg_mesh.h"
#include "rmpbench/render/mesh.h"

namespace rmpbench {
namespace {

double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

TEST(Mesh, BoxIsClosedWithExactVolume) {
  const TriangleMesh m = meshBox(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(meshIsClosed(m));
  EXPECT_NEAR(meshVolume(m), 6.0, 1e-12);  // positive: outward orientation
}

TEST(Mesh, IcosphereConvergesToSphereVolume) {
  // An inscribed icosphere of level s misses ~0.86 % (s = 3), ~0.22 % (s = 4) of the volume.
  for (int s : {3, 4}) {
    const TriangleMesh m = meshSphere(Eigen::Vector3d(0.5, -1, 2), 1.3, s);
    EXPECT_EQ(m.triangles.size(), 20u << (2 * s));
    EXPECT_TRUE(meshIsClosed(m));
    const double rel = 1.0 - meshVolume(m) / sphereVolume(1.3);
    EXPECT_GT(rel, 0.0);
    EXPECT_LT(rel, s == 3 ? 0.01 : 0.0025);
  }
}

TEST(Mesh, TubeIsClosedPolygonalPrism) {
  const int sides = 12;
  const double r = 0.1;
  // An L-shaped path: volume ≈ prism area × length (the corner miters cancel to first order).
  const TriangleMesh m = meshTube({{0, 0, 0}, {2, 0, 0}, {2, 0, 0}, {2, 3, 0}}, r, sides);
  EXPECT_TRUE(meshIsClosed(m));
  const double area = 0.5 * sides * r * r * std::sin(2 * M_PI / sides);
  EXPECT_NEAR(meshVolume(m), area * 5.0, 0.02 * area * 5.0);
  EXPECT_TRUE(meshTube({{0, 0, 0}, {0, 0, 0}}, r).empty());
}

TEST(Mesh, RejectsBadPrimitives) {
  EXPECT_THROW(meshSphere(Eigen::Vector3d::Zero(), 0.0), InputError);
  EXPECT_THROW(meshBox(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, -1, 1)), InputError);
}

// Box [-1, 1]³ minus a sphere of radius 1 centred on the corner (1, 1, 1): an octant notch.
CsgNode notchedBox() {
  return CsgNode::combine(CsgOp::Difference,
                          {CsgNode::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 2, 2)),
                           CsgNode::sphere(Eigen::Vector3d(1, 1, 1), 1.0)});
}
const double kNotchedVolume = 8.0 - sphereVolume(1.0) / 8.0;

TEST(CsgMesh, CgalDifferenceHasAnalyticVolumeAndIsClosed) {
  CsgMeshOptions o;
  o.sphere_subdivisions = 4;
  CsgMeshReport report;
  const TriangleMesh m = meshCsg(notchedBox(), o, &report);
  EXPECT_EQ(report.cgal_nodes, 1);
  EXPECT_EQ(report.fallback_nodes, 0) << (report.messages.empty() ? "" : report.messages[0]);
  EXPECT_TRUE(meshIsClosed(m));
  // 1 %: the brief's acceptance bound; the icosphere's own deficit costs ~0.003 % here.
  EXPECT_NEAR(meshVolume(m), kNotchedVolume, 0.01 * kNotchedVolume);
}

TEST(CsgMesh, CgalDifferenceWithInternalCavity) {
  const CsgNode n = CsgNode::combine(
      CsgOp::Difference, {CsgNode::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 2, 2)),
                          CsgNode::sphere(Eigen::Vector3d::Zero(), 0.8)});
  CsgMeshOptions o;
  o.sphere_subdivisions = 4;
  CsgMeshReport report;
  const TriangleMesh m = meshCsg(n, o, &report);
  EXPECT_EQ(report.fallback_nodes, 0);
  EXPECT_TRUE(meshIsClosed(m));
  const double v = 8.0 - sphereVolume(0.8);
  EXPECT_NEAR(meshVolume(m), v, 0.01 * v);
}

TEST(CsgMesh, CgalIntersectionOfBoxAndSphere) {
  // Sphere R = 1.2 ∩ box [-1, 1]³: the sphere minus six caps of height h = 0.2 (the caps do not
  // reach the box edges, since sqrt(R² − 1) < 1).
  const double R = 1.2, h = R - 1.0;
  const double v = sphereVolume(R) - 6.0 * M_PI * h * h * (3 * R - h) / 3.0;
  const CsgNode n = CsgNode::combine(
      CsgOp::Intersection, {CsgNode::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 2, 2)),
                            CsgNode::sphere(Eigen::Vector3d::Zero(), R)});
  CsgMeshOptions o;
  o.sphere_subdivisions = 4;
  CsgMeshReport report;
  const TriangleMesh m = meshCsg(n, o, &report);
  EXPECT_EQ(report.cgal_nodes, 1);
  EXPECT_TRUE(meshIsClosed(m));
  EXPECT_NEAR(meshVolume(m), v, 0.01 * v);
}

TEST(CsgMesh, ChainedDifferenceOfUnionOperand) {
  // (box ∪ box) − sphere: the union inside a boolean is computed as a solid too.
  const CsgNode u = CsgNode::combine(
      CsgOp::Union, {CsgNode::box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 2)),
                     CsgNode::box(Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(2, 2, 2))});
  const CsgNode n =
      CsgNode::combine(CsgOp::Difference, {u, CsgNode::sphere(Eigen::Vector3d(2.5, 1, 1), 0.5)});
  CsgMeshOptions o;
  o.sphere_subdivisions = 4;
  CsgMeshReport report;
  const TriangleMesh m = meshCsg(n, o, &report);
  EXPECT_EQ(report.cgal_nodes, 2);
  EXPECT_TRUE(meshIsClosed(m));
  const double v = 16.0 - 0.5 * 2 * 2 - sphereVolume(0.5) / 8.0;  // overlap slab 0.5 m thick
  EXPECT_NEAR(meshVolume(m), v, 0.01 * v);
}

TEST(CsgMesh, GridFallbackIsClosedAndClose) {
  CsgMeshOptions o;
  o.use_cgal = false;
  o.fallback_voxel_m = 0.04;
  CsgMeshReport report;
  const TriangleMesh m = meshCsg(notchedBox(), o, &report);
  EXPECT_EQ(report.fallback_nodes, 1);
  ASSERT_EQ(report.messages.size(), 1u);
  EXPECT_NE(report.messages[0].find("marching tetrahedra"), std::string::npos);
  EXPECT_TRUE(meshIsClosed(m));
  // Linear interpolation of a distance bound on a 0.04 m grid: within 2 % for this 2 m part.
  EXPECT_NEAR(meshVolume(m), kNotchedVolume, 0.02 * kNotchedVolume);
  EXPECT_THROW(meshCsgByGrid(notchedBox(), 0.0), InputError);
}

TEST(CsgMesh, UnionIsSoupOfPrimitives) {
  const CsgNode n = CsgNode::combine(
      CsgOp::Union, {CsgNode::box(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 1)),
                     CsgNode::sphere(Eigen::Vector3d(5, 0, 0), 1.0)});
  CsgMeshOptions o;
  o.sphere_subdivisions = 2;
  CsgMeshReport report;
  const TriangleMesh m = meshCsg(n, o, &report);
  EXPECT_EQ(m.triangles.size(), 12u + 320u);
  EXPECT_EQ(report.cgal_nodes + report.fallback_nodes, 0);
  EXPECT_TRUE(meshIsClosed(m));  // disjoint closed parts
}

}  // namespace
}  // namespace rmpbench
