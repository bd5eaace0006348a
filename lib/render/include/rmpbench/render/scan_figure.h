#pragma once
/// The LiDAR scan figure (docs/method.md §7.7, after the paper's moving-obstacle visualization):
/// the returned points of one scan around the robot, each coloured by its beam's metric weight
/// (a colour bar beside the image), the robot, the goal, the obstacles where they are at the
/// scan's time, and arrows for the goal (attractor), obstacle and combined accelerations, with a
/// legend. The caller computes the weights and accelerations (lib/policy); this file only draws.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "rmpbench/render/image.h"
#include "rmpbench/render/renderer.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

/// One arrow from `origin_m` along `vector` (in its own unit, e.g. m/s²), drawn
/// `ScanFigure::arrow_scale` metres per unit.
struct FigureArrow {
  std::string label;  ///< legend text, e.g. "goal acceleration 0.81 m/s^2"
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();
  Eigen::Vector3f color = Eigen::Vector3f(0, 0, 0);
};

/// What the figure shows. Points are drawn as small cubes; a point of weight 0 (beam beyond the
/// policy radius) is grey, the others run through the colour map from 0 to `weight_max`.
struct ScanFigure {
  World world;                            ///< obstacles as they are at the scan's time (no walls)
  std::vector<Eigen::Vector3d> points_m;  ///< returned points, world frame
  std::vector<float> weights;             ///< one per point, >= 0
  float weight_max = 0;                   ///< top of the colour bar; 0 = the largest weight
  std::string weight_label = "beam metric weight";
  Eigen::Vector3d robot_m = Eigen::Vector3d::Zero();
  double robot_radius_m = 0.15;  ///< drawn sphere (the simulated robot may be a point)
  Eigen::Vector3d goal_m = Eigen::Vector3d::Zero();
  bool draw_goal = true;
  std::vector<FigureArrow> arrows;
  double arrow_scale = 0;  ///< metres per arrow unit; 0 = the longest arrow is 1.6 m
  /// Only points and obstacles within this box are drawn (a crop around the robot); empty = all.
  Aabb crop;
  double point_size_m = 0.05;      ///< cube side
  std::vector<std::string> title;  ///< first legend lines (e.g. scenario, sensor, time)
  /// Obstacles are drawn this much inside their surface (spheres and boxes shrunk), so that the
  /// points on them stay visible.
  double obstacle_inset_m = 0.05;
  /// Scale: horizontal rings around the robot at this spacing (m) inside the view; 0 = none.
  double ring_step_m = 1.0;
};

/// Colour of weight w on the figure's map (a viridis-like ramp over [0, w_max]); grey for w <= 0.
Eigen::Vector3f scanWeightColor(float w, float w_max);
/// The grey of zero-weight points.
inline const Eigen::Vector3f kZeroWeightColor{0.72f, 0.72f, 0.72f};
/// The colour of the scale rings.
inline const Eigen::Vector3f kRingColor{0.30f, 0.30f, 0.34f};
/// Grey of the frame drawn around the 3D view (0-255).
inline constexpr uint8_t kFrameGrey = 150;

/// Horizontal closed ring (torus) of `radius_m` around `center_m`, tube `tube_radius_m`.
TriangleMesh meshRing(const Eigen::Vector3d& center_m, double radius_m, double tube_radius_m,
                      int segments = 96, int sides = 6);

/// The radius of the sphere around the camera's target that its view shows whole, for a view
/// `aspect` (width / height) wide: the figure draws nothing beyond it (no cut at the edges).
double scanFigureViewRadius(const Camera& camera, double aspect);

/// The words of `text` (split at spaces), and the words joined into lines at most
/// `max_width_px` wide at glyph `scale` (a longer word is a line of its own).
std::vector<std::string> splitWords(const std::string& text);
std::vector<std::string> wrapWords(const std::string& text, int max_width_px, int scale);

/// Shaft (tube) and conical head from `from_m` to `to_m`; empty if they coincide. Closed.
TriangleMesh meshArrow(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m,
                       double shaft_radius_m, double head_radius_m, double head_length_m,
                       int sides = 16);

/// A camera looking at the robot from azimuth/elevation (degrees), far enough that 2.5 m around the
/// robot (less if the crop box is smaller) fit the view.
Camera scanFigureCamera(const ScanFigure& fig, double azimuth_deg, double elevation_deg);

/// The figure's layout in a width × height image: the legend panel on the left, the 3-D view in
/// the middle, the colour bar (its ramp's pixel rectangle `bar`) on the right, its panel wide
/// enough for every word of `bar_label`.
struct ScanFigureLayout {
  int legend_w = 0;            ///< left panel width
  int view_x = 0, view_w = 0;  ///< 3-D view columns (full height)
  int bar_x = 0, bar_y = 0, bar_w = 0, bar_h = 0;
};
ScanFigureLayout scanFigureLayout(int width, int height,
                                  const std::string& bar_label = "beam metric weight");

/// Renders the figure into a width × height image (the 3-D view off-screen with `samples` MSAA,
/// then the legend and the colour bar with ticks at 0, ½ and the maximum and its label). The
/// arrow scale actually used is written to *arrow_scale_used. InputError for sizes below 320 × 240.
Image renderScanFigure(const ScanFigure& fig, const Camera& camera, int width, int height,
                       int samples = 4, double* arrow_scale_used = nullptr);

}  // namespace rmpbench
