// FieldView lookups on a linear field f(p) = a + b·p sampled at voxel centres: trilinear
// interpolation and its central-difference gradient reproduce a linear field exactly, so the
// only error is float rounding (tolerances below are a few ulps of the values involved).
#include <gtest/gtest.h>

#include <vector>

#include "rmpbench/map/field_view.h"
#include "rmpbench/map/grid.h"

namespace rmpbench {
namespace {

struct LinearField {
  GridSpec grid;
  std::vector<float> values;
  double a = 0.7, b[3] = {0.5, -1.25, 2.0};
  double at(double x, double y, double z) const { return a + b[0] * x + b[1] * y + b[2] * z; }
  FieldView view() const {
    FieldView v;
    v.data = values.data();
    v.nx = grid.nx;
    v.ny = grid.ny;
    v.nz = grid.nz;
    for (int i = 0; i < 3; ++i) v.origin_m[i] = static_cast<float>(grid.origin_m[i]);
    v.voxel_size_m = static_cast<float>(grid.voxel_size_m);
    v.inv_voxel_size = static_cast<float>(1.0 / grid.voxel_size_m);
    return v;
  }
};

LinearField makeField() {
  LinearField f;
  f.grid.origin_m = Eigen::Vector3d(-1.0, 0.5, 2.0);
  f.grid.voxel_size_m = 0.25;
  f.grid.nx = 8;
  f.grid.ny = 6;
  f.grid.nz = 10;
  f.values.resize(f.grid.count());
  for (int i = 0; i < f.grid.nx; ++i)
    for (int j = 0; j < f.grid.ny; ++j)
      for (int k = 0; k < f.grid.nz; ++k) {
        const Eigen::Vector3d c = f.grid.center(i, j, k);
        f.values[f.grid.index(i, j, k)] = static_cast<float>(f.at(c.x(), c.y(), c.z()));
      }
  return f;
}

TEST(FieldView, NearestReturnsTheContainingVoxel) {
  const LinearField f = makeField();
  const FieldView v = f.view();
  // A point a little off the centre of voxel (3, 2, 7).
  const Eigen::Vector3d c = f.grid.center(3, 2, 7) + Eigen::Vector3d(0.1, -0.1, 0.05);
  EXPECT_TRUE(v.insideGrid(c.x(), c.y(), c.z()));
  EXPECT_EQ(v.nearest(c.x(), c.y(), c.z()), f.values[f.grid.index(3, 2, 7)]);
  EXPECT_FALSE(v.insideGrid(-1.01f, 1.f, 3.f));
  EXPECT_FALSE(v.insideGrid(0.f, 0.5f + 6 * 0.25f + 0.01f, 3.f));
}

TEST(FieldView, TrilinearIsExactOnALinearField) {
  const LinearField f = makeField();
  const FieldView v = f.view();
  // Sample points between the first and last voxel centres (no border clamping there).
  for (double tx : {0.13, 0.5, 0.91})
    for (double ty : {0.02, 0.77})
      for (double tz : {0.31, 0.99}) {
        const double x = -1.0 + 0.125 + tx * (8 - 1) * 0.25;
        const double y = 0.5 + 0.125 + ty * (6 - 1) * 0.25;
        const double z = 2.0 + 0.125 + tz * (10 - 1) * 0.25;
        // |f| <= ~8 here; float rounding of a few operations: 2e-5 absolute.
        EXPECT_NEAR(v.trilinear(x, y, z), f.at(x, y, z), 2e-5);
      }
  // At a voxel centre, trilinear = the stored value.
  const Eigen::Vector3d c = f.grid.center(4, 3, 5);
  EXPECT_NEAR(v.trilinear(c.x(), c.y(), c.z()), f.values[f.grid.index(4, 3, 5)], 1e-5);
}

TEST(FieldView, GradientIsTheSlopeOfALinearField) {
  const LinearField f = makeField();
  const FieldView v = f.view();
  // Away from the border by > 1.5 voxels so x ± h stays inside the centre range.
  const Eigen::Vector3d points[2] = {f.grid.center(3, 2, 4) + Eigen::Vector3d(0.03, 0.07, -0.02),
                                     f.grid.center(4, 3, 6) + Eigen::Vector3d(-0.1, 0.0, 0.11)};
  for (const Eigen::Vector3d& p : points) {
    float g[3];
    v.gradient(p.x(), p.y(), p.z(), g);
    // Differences of values ~8 over 2h = 0.5 m: rounding ~1e-6 / 0.5 → 1e-4 is safe.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(g[a], f.b[a], 1e-4) << a;
  }
}

TEST(FieldView, TrilinearClampsAtTheBorder) {
  const LinearField f = makeField();
  const FieldView v = f.view();
  // Below the first centre along x the field is constant (clamped) in x.
  const Eigen::Vector3d c = f.grid.center(0, 2, 3);
  EXPECT_NEAR(v.trilinear(c.x() - 0.1, c.y(), c.z()), f.values[f.grid.index(0, 2, 3)], 1e-5);
}

}  // namespace
}  // namespace rmpbench
