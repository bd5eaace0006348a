// The LiDAR scan figure (docs/method.md §7.7): the colour map's end points, the arrow mesh against
// its analytic volume, and a rendered figure whose colour bar, legend and 3-D view are checked
// pixel by pixel.
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/core/error.h"
#include "rmpbench/render/mesh.h"
#include "rmpbench/render/scan_figure.h"

namespace rmpbench {
namespace {

std::array<uint8_t, 3> rgb8(const Eigen::Vector3f& c) {
  return {static_cast<uint8_t>(std::lround(255 * c.x())),
          static_cast<uint8_t>(std::lround(255 * c.y())),
          static_cast<uint8_t>(std::lround(255 * c.z()))};
}

bool near(const std::array<uint8_t, 4>& p, const std::array<uint8_t, 3>& c, int tol) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(static_cast<int>(p[k]) - static_cast<int>(c[k])) > tol) return false;
  return true;
}

TEST(ScanFigure, WeightColourMapEndsAndZero) {
  // Zero (and negative, NaN) weights are grey; the top of the map is viridis' yellow, the bottom
  // its dark purple.
  EXPECT_EQ(rgb8(scanWeightColor(0.f, 1.f)), rgb8(kZeroWeightColor));
  EXPECT_EQ(rgb8(scanWeightColor(-1.f, 1.f)), rgb8(kZeroWeightColor));
  EXPECT_EQ(rgb8(scanWeightColor(std::nanf(""), 1.f)), rgb8(kZeroWeightColor));
  EXPECT_EQ(rgb8(scanWeightColor(2.f, 2.f)), rgb8(Eigen::Vector3f(0.993f, 0.906f, 0.144f)));
  EXPECT_EQ(rgb8(scanWeightColor(5.f, 2.f)), rgb8(Eigen::Vector3f(0.993f, 0.906f, 0.144f)));
  EXPECT_EQ(rgb8(scanWeightColor(1e-9f, 2.f)), rgb8(Eigen::Vector3f(0.267f, 0.005f, 0.329f)));
  EXPECT_EQ(rgb8(scanWeightColor(1.f, 2.f)), rgb8(Eigen::Vector3f(0.128f, 0.567f, 0.551f)));
}

TEST(ScanFigure, ArrowIsClosedWithTheVolumeOfPrismAndPyramid) {
  // An n-sided arrow is a prism (shaft) plus a pyramid (head) over regular n-gons: exact volume
  // A(r)·(L − h) + A(R)·h/3 with A(r) = n/2·r²·sin(2π/n).
  const int n = 16;
  const double L = 2.0, r = 0.05, R = 0.12, h = 0.3;
  const Eigen::Vector3d a(1, 2, 3), b = a + L * Eigen::Vector3d(1, -2, 0.5).normalized();
  const TriangleMesh m = meshArrow(a, b, r, R, h, n);
  EXPECT_TRUE(meshIsClosed(m));
  auto area = [&](double rr) { return 0.5 * n * rr * rr * std::sin(2 * M_PI / n); };
  const double expect = area(r) * (L - h) + area(R) * h / 3;
  EXPECT_NEAR(meshVolume(m), expect, 1e-9 * expect);  // > 0: outward orientation
  EXPECT_TRUE(meshArrow(a, a, r, R, h, n).empty());
  // A short arrow keeps a shaft: the head is at most 60 % of the length.
  const TriangleMesh s = meshArrow(a, a + Eigen::Vector3d(0.1, 0, 0), r, R, h, n);
  EXPECT_NEAR(meshVolume(s), area(r) * 0.04 + area(R) * 0.06 / 3, 1e-12);
}

/// A figure of one sphere obstacle at (2, 0, 1) seen from a robot at the origin: points on its
/// near face with weights growing toward the centre, two arrows.
ScanFigure sphereFigure() {
  ScanFigure f;
  f.world.bounds = Aabb{Eigen::Vector3d(-4, -4, -1), Eigen::Vector3d(4, 4, 3)};
  f.world.geometry =
      CsgNode::combine(CsgOp::Union, {CsgNode::sphere(Eigen::Vector3d(2, 0, 1), 0.6)});
  f.robot_m = Eigen::Vector3d(0, 0, 1);
  f.goal_m = Eigen::Vector3d(-1, 0.5, 1);
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const double az = i * 0.012, el = j * 0.012;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      const auto hit = f.world.raycast(f.robot_m, d, 10);
      if (!hit) continue;
      f.points_m.push_back(f.robot_m + *hit * d);
      f.weights.push_back(static_cast<float>(1.0 - std::hypot(az, el) / 0.4));
    }
  f.arrows = {
      {"goal 1.00 m/s^2", f.robot_m, Eigen::Vector3d(-1, 0.5, 0), {0.05f, 0.62f, 0.10f}},
      {"obstacle 0.80 m/s^2", f.robot_m, Eigen::Vector3d(-0.8, 0, 0), {0.88f, 0.08f, 0.05f}}};
  f.title = {"test figure"};
  return f;
}

TEST(ScanFigure, RenderHasColourBarLegendAndView) {
  const ScanFigure f = sphereFigure();
  ASSERT_GT(f.points_m.size(), 500u);
  const int W = 800, H = 560;
  const Camera cam = scanFigureCamera(f, 200, 30);
  const Image img = renderScanFigure(f, cam, W, H, 1);
  ASSERT_EQ(img.width, W);
  ASSERT_EQ(img.height, H);
  const ScanFigureLayout lay = scanFigureLayout(W, H);
  ASSERT_GT(lay.view_w, 0);
  ASSERT_GT(lay.bar_h, 20);
  // Colour bar: the ramp's top row is the largest weight's colour, its bottom row the smallest
  // positive one's, its middle the middle of the map.
  float wmax = 0;
  for (float w : f.weights) wmax = std::max(wmax, w);
  const int cx = lay.bar_x + lay.bar_w / 2;
  EXPECT_TRUE(near(img.pixel(cx, lay.bar_y), rgb8(scanWeightColor(wmax, wmax)), 1));
  EXPECT_TRUE(
      near(img.pixel(cx, lay.bar_y + lay.bar_h - 1), rgb8(scanWeightColor(1e-30f, wmax)), 1));
  EXPECT_TRUE(near(img.pixel(cx, lay.bar_y + (lay.bar_h - 1) / 2),
                   rgb8(scanWeightColor(0.5f * wmax, wmax)), 4));
  // Tick labels: dark text pixels right of the bar, near its top and bottom.
  auto dark = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = std::max(0, y0); y < std::min(H, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(W, x1); ++x) {
        const auto p = img.pixel(x, y);
        n += p[0] < 80 && p[1] < 80 && p[2] < 80;
      }
    return n;
  };
  EXPECT_GT(dark(lay.bar_x + lay.bar_w + 6, lay.bar_y - 12, W, lay.bar_y + 12), 10);
  EXPECT_GT(
      dark(lay.bar_x + lay.bar_w + 6, lay.bar_y + lay.bar_h - 12, W, lay.bar_y + lay.bar_h + 12),
      10);
  // Legend: text in the left panel and the arrows' swatches in their exact colours.
  EXPECT_GT(dark(0, 0, lay.legend_w, H / 2), 200);
  for (const FigureArrow& a : f.arrows) {
    bool found = false;
    for (int y = 0; y < H / 2 && !found; ++y)
      for (int x = 0; x < lay.legend_w && !found; ++x)
        found = near(img.pixel(x, y), rgb8(a.color), 0);
    EXPECT_TRUE(found) << a.label;
  }
  // The 3-D view is not blank, and the points are in it: without them, many pixels change.
  int drawn = 0;
  for (int y = 0; y < H; ++y)
    for (int x = lay.view_x; x < lay.view_x + lay.view_w; ++x) {
      const auto p = img.pixel(x, y);
      drawn += p[0] < 245 || p[1] < 245 || p[2] < 245;
    }
  EXPECT_GT(drawn, lay.view_w * H / 50);
  ScanFigure bare = f;
  bare.points_m.clear();
  bare.weights.clear();
  bare.weight_max = wmax;
  const Image without = renderScanFigure(bare, cam, W, H, 1);
  int changed = 0;
  for (int y = 0; y < H; ++y)
    for (int x = lay.view_x; x < lay.view_x + lay.view_w; ++x)
      changed += img.pixel(x, y) != without.pixel(x, y);
  EXPECT_GT(changed, 300);
}

// What the view cuts off ends at its frame (the old figure ended the far returns at a bare
// vertical line in the white page), and the far returns are still drawn: a ring of points 6 m
// around the robot, beyond the sphere the camera shows whole, shows inside the view.
TEST(ScanFigure, FarPointsAreDrawnAndTheViewIsFramed) {
  ScanFigure f = sphereFigure();
  for (int i = 0; i < 2000; ++i) {
    const double a = 2 * M_PI * i / 2000;
    f.points_m.push_back(f.robot_m + Eigen::Vector3d(6 * std::cos(a), 6 * std::sin(a), -0.5));
    f.weights.push_back(0.f);
  }
  const int W = 800, H = 560;
  const Camera cam = scanFigureCamera(f, 200, 30);
  const Image img = renderScanFigure(f, cam, W, H, 1);
  const ScanFigureLayout lay = scanFigureLayout(W, H);
  int off_frame = 0;
  for (int y = 0; y < H; ++y)
    for (int x : {lay.view_x, lay.view_x + lay.view_w - 1}) {
      const auto p = img.pixel(x, y);
      off_frame += p[0] != kFrameGrey || p[1] != kFrameGrey || p[2] != kFrameGrey;
    }
  EXPECT_EQ(off_frame, 0) << "pixels of the view's side edges not in the frame's grey";
  const double r = scanFigureViewRadius(cam, static_cast<double>(lay.view_w) / H);
  EXPECT_GT(r, 1.5);
  EXPECT_LT(r, 6.0);  // so the 6 m ring is beyond it
  // The far ring's grey (kZeroWeightColor, shaded) appears somewhere in the view.
  ScanFigure near = sphereFigure();
  const Image without = renderScanFigure(near, cam, W, H, 1);
  int differ = 0;
  for (int y = 1; y < H - 1; ++y)
    for (int x = lay.view_x + 1; x < lay.view_x + lay.view_w - 1; ++x)
      differ += img.pixel(x, y) != without.pixel(x, y);
  EXPECT_GT(differ, 200) << "the points beyond the view sphere were left out";
}

// The colour bar's label stays inside the bar panel at every size, with a margin to the image's
// right edge (no clipped letters), and the scale rings are in the legend and in the view.
TEST(ScanFigure, BarLabelFitsAndRingsShowTheScale) {
  for (const auto& wh : {std::pair{800, 560}, std::pair{1200, 800}, std::pair{1900, 1000}}) {
    const int W = wh.first, H = wh.second;
    ScanFigure f = sphereFigure();
    f.weight_label = "beam metric weight (trace)";
    const Camera cam = scanFigureCamera(f, 200, 30);
    const Image img = renderScanFigure(f, cam, W, H, 1);
    const ScanFigureLayout lay = scanFigureLayout(W, H, f.weight_label);
    int label = 0, margin = 0;
    for (int y = 0; y < lay.bar_y - 2; ++y)
      for (int x = lay.view_x + lay.view_w; x < W; ++x) {
        const auto p = img.pixel(x, y);
        const bool dark = p[0] < 80 && p[1] < 80 && p[2] < 80;
        label += dark;
        margin += dark && x >= W - 6;
      }
    EXPECT_GT(label, 30) << W << "x" << H << ": no label above the bar";
    EXPECT_EQ(margin, 0) << W << "x" << H << ": label within 6 px of the right edge";
    // Nothing of the label over the 3-D view: its right end is as without a label.
    ScanFigure unlabelled = f;
    unlabelled.weight_label.clear();
    const Image bare = renderScanFigure(unlabelled, cam, W, H, 1);
    const ScanFigureLayout bare_lay = scanFigureLayout(W, H, unlabelled.weight_label);
    ASSERT_EQ(bare_lay.view_w, lay.view_w) << "the label's words fit the default panel here";
    int left_of_panel = 0;
    for (int y = 0; y < lay.bar_y - 2; ++y)
      for (int x = lay.view_x + lay.view_w - 60; x < lay.view_x + lay.view_w; ++x)
        left_of_panel += img.pixel(x, y) != bare.pixel(x, y);
    EXPECT_EQ(left_of_panel, 0) << W << "x" << H;
    bool swatch = false;
    for (int y = 0; y < H && !swatch; ++y)
      for (int x = 0; x < lay.legend_w && !swatch; ++x)
        swatch = near(img.pixel(x, y), rgb8(kRingColor), 0);
    EXPECT_TRUE(swatch) << "no scale-ring entry in the legend";
    ScanFigure plain = f;
    plain.ring_step_m = 0;
    const Image without = renderScanFigure(plain, cam, W, H, 1);
    int changed = 0;
    for (int y = 0; y < H; ++y)
      for (int x = lay.view_x; x < lay.view_x + lay.view_w; ++x)
        changed += img.pixel(x, y) != without.pixel(x, y);
    EXPECT_GT(changed, 200) << "the rings are not drawn";
  }
}

TEST(ScanFigure, RingIsClosed) {
  const TriangleMesh m = meshRing(Eigen::Vector3d(0, 0, 1), 1.0, 0.02, 64, 8);
  EXPECT_TRUE(meshIsClosed(m));
  // Pappus: cross-section area (an octagon, 4 sin(π/4) r²) times the path of its centroid (the
  // 64-gon of radius R, 64 · 2R sin(π/64)); the polygonal torus is within 1 % of that.
  const double area = 4 * std::sin(M_PI / 4) * 0.02 * 0.02;
  const double path = 64 * 2 * 1.0 * std::sin(M_PI / 64);
  EXPECT_NEAR(meshVolume(m), area * path, 0.01 * area * path);
}

TEST(ScanFigure, TooSmallIsAnInputError) {
  EXPECT_THROW(renderScanFigure(sphereFigure(), Camera{}, 200, 100, 1), InputError);
}

}  // namespace
}  // namespace rmpbench
