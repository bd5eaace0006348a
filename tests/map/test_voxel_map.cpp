// Maps of real worlds (rmpb_worlds): grid geometry, occupancy against World::isOccupied, the ESDF
// against the analytic signed distance, TSDF, views, option validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {
namespace {

/// A 4 m arena with 0.2 m walls and a union of spheres and boxes (exact signedDistance).
World unionWorld() {
  World w;
  w.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 4, 4)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(
      CsgOp::Union, {CsgNode::sphere(Eigen::Vector3d(1.3, 1.2, 2.0), 0.7),
                     CsgNode::sphere(Eigen::Vector3d(2.9, 2.6, 1.4), 0.55),
                     CsgNode::box(Eigen::Vector3d(2.6, 1.1, 2.8), Eigen::Vector3d(0.9, 1.3, 0.6)),
                     CsgNode::box(Eigen::Vector3d(1.5, 3.0, 1.0), Eigen::Vector3d(1.2, 0.5, 0.8))});
  return w;
}

/// Adds a carved feature (difference) so occupancy is tested on a non-union tree too.
World csgWorld() {
  World w = unionWorld();
  std::vector<CsgNode> children = w.geometry.children;
  children.push_back(CsgNode::combine(
      CsgOp::Difference, {CsgNode::box(Eigen::Vector3d(3.0, 3.0, 3.0), Eigen::Vector3d(1, 1, 1)),
                          CsgNode::sphere(Eigen::Vector3d(3.0, 3.0, 3.4), 0.6)}));
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(children));
  return w;
}

std::string errorOf(const World& w, const MapOptions& o) {
  try {
    buildMap(w, o);
  } catch (const InputError& e) {
    return std::string("InputError: ") + e.what();
  } catch (const ResourceError& e) {
    return std::string("ResourceError: ") + e.what();
  }
  return "no error";
}

TEST(GridSpec, CoveringCountsVoxels) {
  const Aabb arena{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10.4, 10.4, 10.4)};
  for (auto [v, n] : {std::pair{0.2, 52}, {0.1, 104}, {0.05, 208}, {0.3, 35}}) {
    const GridSpec g = GridSpec::covering(arena, v);
    EXPECT_EQ(g.nx, n) << v;
    EXPECT_EQ(g.ny, n);
    EXPECT_EQ(g.nz, n);
  }
  const GridSpec g =
      GridSpec::covering(Aabb{Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(1, 0.5, 2.9)}, 0.25);
  EXPECT_EQ(g.nx, 8);
  EXPECT_EQ(g.ny, 2);
  EXPECT_EQ(g.nz, 4);  // ceil(3.6)
  EXPECT_TRUE(g.center(0, 0, 0).isApprox(Eigen::Vector3d(-0.875, 0.125, 2.125)));
  EXPECT_EQ(g.index(1, 1, 3), (1u * 2 + 1) * 4 + 3);
}

TEST(GridSpec, CoveringRejectsBadVoxelSizes) {
  const Aabb arena{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 10)};
  for (double v : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity(), 1e-4}) {
    try {
      GridSpec::covering(arena, v);
      ADD_FAILURE() << "voxel " << v << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("voxel_size"), std::string::npos) << e.what();
    }
  }
}

TEST(Occupancy, MatchesIsOccupiedAtCentres) {
  for (const World& w : {unionWorld(), csgWorld()}) {
    const GridSpec g = GridSpec::covering(w.bounds, 0.1);
    std::vector<uint8_t> occ;
    computeOccupancy(w, g, 0.0, 2, occ);
    size_t mismatches = 0, n_occ = 0;
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        for (int k = 0; k < g.nz; ++k) {
          const bool expect = w.isOccupied(g.center(i, j, k));  // exact: the same predicate
          mismatches += (occ[g.index(i, j, k)] != 0) != expect;
          n_occ += expect;
        }
    EXPECT_EQ(mismatches, 0u);
    EXPECT_GT(n_occ, 0u);
    EXPECT_LT(n_occ, g.count());
  }
}

TEST(Occupancy, RobotRadiusInflates) {
  const World w = unionWorld();
  const GridSpec g = GridSpec::covering(w.bounds, 0.1);
  std::vector<uint8_t> occ0, occ;
  computeOccupancy(w, g, 0.0, 2, occ0);
  computeOccupancy(w, g, 0.25, 2, occ);
  size_t mismatches = 0, grew = 0;
  for (int i = 0; i < g.nx; ++i)
    for (int j = 0; j < g.ny; ++j)
      for (int k = 0; k < g.nz; ++k) {
        const Eigen::Vector3d p = g.center(i, j, k);
        const bool expect = w.isOccupied(p) || w.signedDistance(p) <= 0.25;
        const size_t a = g.index(i, j, k);
        mismatches += (occ[a] != 0) != expect;
        EXPECT_GE(occ[a], occ0[a]);
        grew += occ[a] > occ0[a];
      }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GT(grew, 0u);
}

TEST(Occupancy, ThreadCountDoesNotChangeResult) {
  const World w = csgWorld();
  const GridSpec g = GridSpec::covering(w.bounds, 0.1);
  std::vector<uint8_t> a, b;
  computeOccupancy(w, g, 0.1, 1, a);
  computeOccupancy(w, g, 0.1, 3, b);
  EXPECT_EQ(a, b);
}

TEST(BuildMap, EsdfWithinOneVoxelDiagonalOfAnalyticDistance) {
  const World w = unionWorld();
  for (double voxel : {0.1, 0.07}) {
    MapOptions o;
    o.voxel_size_m = voxel;
    const VoxelMap m = buildMap(w, o);
    const GridSpec& g = m.grid;
    // Voxel-centre sampling moves the surface by at most one voxel diagonal: nearest occupied
    // (free) centre vs nearest surface point. Obstacles are several voxels thick, so no feature
    // vanishes. The tolerance is that diagonal (plus 1e-6 for float storage).
    const double tol = std::sqrt(3.0) * voxel + 1e-6;
    double worst_free = 0, worst_occ = 0;
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        for (int k = 0; k < g.nz; ++k) {
          const double sd = w.signedDistance(g.center(i, j, k));
          const double e = m.esdf_m[g.index(i, j, k)];
          EXPECT_EQ(e < 0, m.occupied[g.index(i, j, k)] == 1);
          (e > 0 ? worst_free : worst_occ) =
              std::max(e > 0 ? worst_free : worst_occ, std::abs(e - sd));
        }
    EXPECT_LE(worst_free, tol) << "voxel " << voxel;
    EXPECT_LE(worst_occ, tol) << "voxel " << voxel;
  }
}

TEST(BuildMap, ThreadsGiveBitwiseIdenticalMaps) {
  const World w = csgWorld();
  MapOptions o;
  o.voxel_size_m = 0.08;
  o.threads = 1;
  const VoxelMap a = buildMap(w, o);
  o.threads = 2;
  const VoxelMap b = buildMap(w, o);
  EXPECT_EQ(a.occupied, b.occupied);
  ASSERT_EQ(a.esdf_m.size(), b.esdf_m.size());
  EXPECT_EQ(std::memcmp(a.esdf_m.data(), b.esdf_m.data(), a.esdf_m.size() * sizeof(float)), 0);
}

// A run's stop ends the map being built: a set flag throws MapCancelled (before, a Ctrl-C waited
// for the whole build: 7.7 s at 0.025 m voxels); an unset one changes no bit.
TEST(BuildMap, CancelFlagStopsTheBuildAndOtherwiseChangesNothing) {
  MapOptions o;
  o.voxel_size_m = 0.1;
  const VoxelMap plain = buildMap(unionWorld(), o);
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  const VoxelMap with_flag = buildMap(unionWorld(), o);
  EXPECT_EQ(plain.occupied, with_flag.occupied);
  EXPECT_EQ(0, std::memcmp(plain.esdf_m.data(), with_flag.esdf_m.data(),
                           plain.esdf_m.size() * sizeof(float)));
  cancel = true;
  EXPECT_THROW(buildMap(unionWorld(), o), MapCancelled);
}

// One memory estimate for every caller (buildMap, the run's preflight and chunks, `map`): 9 bytes
// a voxel of the covering grid, TSDF counted whether or not this build makes one.
TEST(BuildMap, MemoryEstimateIsOneFigurePerWorldAndVoxelSize) {
  const World w = unionWorld();
  MapOptions o;
  o.voxel_size_m = 0.13;  // does not divide the arena: the last voxel reaches past it
  const double voxels = static_cast<double>(GridSpec::covering(w.bounds, o.voxel_size_m).count());
  EXPECT_EQ(mapMemoryBytes(w, o), 9.0 * voxels);
  o.build_tsdf = false;
  EXPECT_EQ(mapMemoryBytes(w, o), 9.0 * voxels);
  o.voxel_size_m = 1e-9;  // beyond any integer count: capped, and refused as a resource
  EXPECT_EQ(mapMemoryBytes(w, o), 1.8e19);
  EXPECT_THROW(checkMapFits(w, o), ResourceError);
}

TEST(BuildMap, TsdfIsClampedEsdf) {
  const World w = unionWorld();
  MapOptions o;
  o.voxel_size_m = 0.1;
  o.tsdf_truncation_vox = 2.0;
  MapTimings t;
  const VoxelMap m = buildMap(w, o, &t);
  EXPECT_FLOAT_EQ(m.tsdf_truncation_m, 0.2f);
  ASSERT_EQ(m.tsdf_m.size(), m.esdf_m.size());
  size_t clamped_pos = 0, clamped_neg = 0;
  for (size_t v = 0; v < m.esdf_m.size(); ++v) {
    EXPECT_EQ(m.tsdf_m[v], std::clamp(m.esdf_m[v], -0.2f, 0.2f));  // exact: a clamp
    clamped_pos += m.esdf_m[v] > 0.2f;
    clamped_neg += m.esdf_m[v] < -0.2f;
  }
  EXPECT_GT(clamped_pos, 0u);
  EXPECT_GT(clamped_neg, 0u);
  EXPECT_GT(t.total_s, 0.0);
  EXPECT_GE(t.total_s, t.occupancy_s + t.esdf_s);
  o.build_tsdf = false;
  EXPECT_TRUE(buildMap(w, o).tsdf_m.empty());
}

TEST(BuildMap, ViewsDescribeTheGrid) {
  const World w = unionWorld();
  MapOptions o;
  o.voxel_size_m = 0.125;
  const VoxelMap m = buildMap(w, o);
  const FieldView v = m.esdfView();
  EXPECT_EQ(v.data, m.esdf_m.data());
  EXPECT_EQ(v.nx, 32);
  EXPECT_EQ(v.voxel_size_m, 0.125f);
  EXPECT_EQ(v.inv_voxel_size, 8.0f);
  const Eigen::Vector3d c = m.grid.center(5, 17, 9);
  EXPECT_EQ(v.nearest(c.x(), c.y(), c.z()), m.esdf_m[m.grid.index(5, 17, 9)]);
  EXPECT_EQ(m.tsdfView().data, m.tsdf_m.data());
}

TEST(BuildMap, OccupiedFractionOfAllVoxelsAndOfTheInterior) {
  World w;
  w.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 2)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, {});
  MapOptions o;
  o.voxel_size_m = 0.1;
  const VoxelMap m = buildMap(w, o);
  // Walls only: 20³ voxels, the interior 16³ centres free (centres never lie on a wall face).
  EXPECT_NEAR(m.occupiedFraction(), 1.0 - 4096.0 / 8000.0, 1e-12);
  EXPECT_EQ(m.occupiedFraction(w.interior()), 0.0);
}

TEST(BuildMap, NegativeVoxelSizeIsAnInputErrorNamingTheField) {
  MapOptions o;
  o.voxel_size_m = -0.1;
  const std::string e = errorOf(unionWorld(), o);
  EXPECT_EQ(e.rfind("InputError", 0), 0u) << e;
  EXPECT_NE(e.find("voxel_size"), std::string::npos) << e;
}

TEST(BuildMap, NanVoxelSizeIsAnInputErrorNamingTheField) {
  MapOptions o;
  o.voxel_size_m = std::nan("");
  const std::string e = errorOf(unionWorld(), o);
  EXPECT_EQ(e.rfind("InputError", 0), 0u) << e;
  EXPECT_NE(e.find("voxel_size"), std::string::npos) << e;
}

TEST(BuildMap, NegativeRobotRadiusIsAnInputErrorNamingTheField) {
  MapOptions o;
  o.robot_radius_m = -0.01;
  const std::string e = errorOf(unionWorld(), o);
  EXPECT_EQ(e.rfind("InputError", 0), 0u) << e;
  EXPECT_NE(e.find("robot_radius"), std::string::npos) << e;
}

TEST(BuildMap, BadTruncationIsAnInputErrorNamingTheField) {
  MapOptions o;
  o.tsdf_truncation_vox = -1;
  std::string e = errorOf(unionWorld(), o);
  EXPECT_EQ(e.rfind("InputError", 0), 0u) << e;
  EXPECT_NE(e.find("tsdf_truncation"), std::string::npos) << e;
  o.tsdf_truncation_vox = std::nan("");
  e = errorOf(unionWorld(), o);
  EXPECT_NE(e.find("tsdf_truncation"), std::string::npos) << e;
}

TEST(BuildMap, TooLargeGridIsAResourceErrorBeforeAllocating) {
  World w = unionWorld();
  w.bounds.max = Eigen::Vector3d(10, 10, 10);
  MapOptions o;
  o.voxel_size_m = 1e-4;  // 1e15 voxels: must fail in the check, not in an allocation
  const std::string e = errorOf(w, o);
  EXPECT_EQ(e.rfind("ResourceError", 0), 0u) << e;
  EXPECT_NE(e.find("voxel"), std::string::npos) << e;
}

}  // namespace
}  // namespace rmpbench
