// The LiDAR scan figure: weight-coloured points, robot, goal, obstacles, acceleration arrows,
// legend and colour bar (docs/method.md §7.7).
#include "rmpbench/render/scan_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rmpbench/core/error.h"
#include "rmpbench/render/csg_mesh.h"
#include "rmpbench/render/legend.h"
#include "rmpbench/render/mesh.h"

namespace rmpbench {

namespace {

using V3 = Eigen::Vector3d;

bool emptyBox(const Aabb& b) { return !((b.max - b.min).array() > 0).all(); }

std::string fmt3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

std::vector<std::string> splitWords(const std::string& text) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    const size_t j = std::min(text.find(' ', i), text.size());
    if (j > i) words.push_back(text.substr(i, j - i));
    i = j;
  }
  return words;
}

std::vector<std::string> wrapWords(const std::string& text, int max_width_px, int scale) {
  std::vector<std::string> lines;
  for (const std::string& word : splitWords(text)) {
    if (!lines.empty() && textWidth(lines.back() + " " + word, scale) <= max_width_px)
      lines.back() += " " + word;
    else
      lines.push_back(word);
  }
  return lines;
}

double scanFigureViewRadius(const Camera& camera, double aspect) {
  // A sphere of radius r at distance D from the eye lies inside a cone of half-angle θ iff
  // r <= D sin θ; the view's narrower half-angle decides (3 % margin for the point cubes).
  const double half_v = 0.5 * camera.fov_y_deg * M_PI / 180.0;
  const double half_h = std::atan(std::tan(half_v) * aspect);
  return 0.97 * camera.distance_m * std::sin(std::min(half_v, half_h));
}

TriangleMesh meshRing(const Eigen::Vector3d& center_m, double radius_m, double tube_radius_m,
                      int segments, int sides) {
  TriangleMesh m;
  segments = std::max(3, segments);
  sides = std::max(3, sides);
  for (int i = 0; i < segments; ++i) {
    const double u = 2 * M_PI * i / segments;
    const V3 radial(std::cos(u), std::sin(u), 0);
    for (int k = 0; k < sides; ++k) {
      const double v = 2 * M_PI * k / sides;
      m.vertices_m.push_back(center_m + (radius_m + tube_radius_m * std::cos(v)) * radial +
                             V3(0, 0, tube_radius_m * std::sin(v)));
    }
  }
  const auto at = [&](int i, int k) {
    return static_cast<uint32_t>((i % segments) * sides + (k % sides));
  };
  for (int i = 0; i < segments; ++i)
    for (int k = 0; k < sides; ++k) {  // outward: (next segment) × (next side) points out
      m.triangles.push_back({at(i, k), at(i + 1, k), at(i + 1, k + 1)});
      m.triangles.push_back({at(i, k), at(i + 1, k + 1), at(i, k + 1)});
    }
  return m;
}

Eigen::Vector3f scanWeightColor(float w, float w_max) {
  if (!(w > 0.f) || !(w_max > 0.f)) return kZeroWeightColor;
  // Five stops of matplotlib's viridis (dark purple → blue → teal → green → yellow).
  static const float kStops[5][3] = {{0.267f, 0.005f, 0.329f},
                                     {0.229f, 0.322f, 0.546f},
                                     {0.128f, 0.567f, 0.551f},
                                     {0.369f, 0.789f, 0.383f},
                                     {0.993f, 0.906f, 0.144f}};
  const float t = std::clamp(w / w_max, 0.f, 1.f) * 4.f;
  const int i = std::min(3, static_cast<int>(t));
  const float f = t - static_cast<float>(i);
  return Eigen::Vector3f((1 - f) * kStops[i][0] + f * kStops[i + 1][0],
                         (1 - f) * kStops[i][1] + f * kStops[i + 1][1],
                         (1 - f) * kStops[i][2] + f * kStops[i + 1][2]);
}

TriangleMesh meshArrow(const V3& from_m, const V3& to_m, double shaft_radius_m,
                       double head_radius_m, double head_length_m, int sides) {
  TriangleMesh m;
  const V3 d = to_m - from_m;
  const double len = d.norm();
  if (!(len > 1e-9)) return m;
  const V3 u = d / len;
  const V3 a = std::abs(u.z()) < 0.9 ? V3(0, 0, 1) : V3(1, 0, 0);
  const V3 e1 = u.cross(a).normalized(), e2 = u.cross(e1);
  const double head = std::min(head_length_m, 0.6 * len);
  const V3 neck = to_m - head * u;
  sides = std::max(3, sides);
  auto ring = [&](const V3& c, double r) {
    const uint32_t base = static_cast<uint32_t>(m.vertices_m.size());
    for (int k = 0; k < sides; ++k) {
      const double t = 2 * M_PI * k / sides;
      m.vertices_m.push_back(c + r * (std::cos(t) * e1 + std::sin(t) * e2));
    }
    return base;
  };
  const uint32_t r0 = ring(from_m, shaft_radius_m);  // shaft start
  const uint32_t r1 = ring(neck, shaft_radius_m);    // shaft end
  const uint32_t r2 = ring(neck, head_radius_m);     // head base
  const uint32_t c0 = static_cast<uint32_t>(m.vertices_m.size());
  m.vertices_m.push_back(from_m);
  const uint32_t tip = c0 + 1;
  m.vertices_m.push_back(to_m);
  const uint32_t n = static_cast<uint32_t>(sides);
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t k1 = (k + 1) % n;
    // e1 × e2 = u: the rings run counter-clockwise seen from the tip; every face outward.
    m.triangles.push_back({c0, r0 + k1, r0 + k});       // start cap, facing −u
    m.triangles.push_back({r0 + k, r0 + k1, r1 + k1});  // shaft
    m.triangles.push_back({r0 + k, r1 + k1, r1 + k});
    m.triangles.push_back({r1 + k, r1 + k1, r2 + k1});  // annulus at the neck, facing −u
    m.triangles.push_back({r1 + k, r2 + k1, r2 + k});
    m.triangles.push_back({r2 + k, r2 + k1, tip});  // cone
  }
  return m;
}

namespace {
/// Glyph scale of the whole figure: the legend's for its panel (1 up to 1800 px wide).
int figureScale(int w) { return w >= 1800 ? 2 : 1; }
}  // namespace

ScanFigureLayout scanFigureLayout(int w, int h, const std::string& bar_label) {
  const int s = figureScale(w);
  ScanFigureLayout l;
  l.legend_w = std::min(w * 2 / 5, 34 * 10 * s);
  // The bar's panel: its tick labels, and every word of its label with a margin each side.
  int bar_panel = textWidth("0.000e+00", s) + 40 * s;
  for (const std::string& word : splitWords(bar_label))
    bar_panel = std::max(bar_panel, textWidth(word, s) + 24 * s);
  l.view_x = l.legend_w;
  l.view_w = std::max(1, w - l.legend_w - bar_panel);
  l.bar_w = 18 * s;
  l.bar_h = std::max(20, h / 2);
  l.bar_x = l.view_x + l.view_w + 8 * s;
  l.bar_y = (h - l.bar_h) / 2;
  return l;
}

Camera scanFigureCamera(const ScanFigure& fig, double azimuth_deg, double elevation_deg) {
  Camera cam;
  cam.target_m = fig.robot_m;
  cam.azimuth_deg = azimuth_deg;
  cam.elevation_deg = elevation_deg;
  double radius = 2.5;  // the view fits 2.5 m around the robot (the crop may reach further)
  if (!emptyBox(fig.crop))
    radius = std::min(radius, 0.5 * std::max(fig.crop.extent().x(), fig.crop.extent().y()));
  cam.distance_m = 1.1 * radius / std::sin(0.5 * cam.fov_y_deg * M_PI / 180.0);
  return cam;
}

namespace {

CsgNode inset(const CsgNode& n, double d) {
  CsgNode c = n;
  if (n.op == CsgOp::Sphere) c.radius_m = std::max(0.5 * n.radius_m, n.radius_m - d);
  if (n.op == CsgOp::Box)
    c.size_m = (n.size_m.array() - 2 * d).max(0.5 * n.size_m.array()).matrix();
  for (auto& ch : c.children) ch = inset(ch, d);
  return c;
}

}  // namespace

Image renderScanFigure(const ScanFigure& fig, const Camera& camera, int width, int height,
                       int samples, double* arrow_scale_used) {
  if (width < 320 || height < 240)
    throw InputError("scan figure: size " + std::to_string(width) + "x" + std::to_string(height) +
                     " below 320x240");
  const ScanFigureLayout lay = scanFigureLayout(width, height, fig.weight_label);
  // What the camera sees whole: a sphere of this radius around the view centre; the scale rings
  // stay inside it. Points and obstacles beyond it are still drawn (the room around the robot is
  // the figure's context) and end at the view's edges, which a frame marks (below).
  const double view_r =
      scanFigureViewRadius(camera, static_cast<double>(lay.view_w) / static_cast<double>(height));
  const V3 centre = camera.target_m;
  const bool crop = !emptyBox(fig.crop);
  float wmax = fig.weight_max;
  if (!(wmax > 0.f))
    for (float w : fig.weights) wmax = std::max(wmax, w);
  Scene scene;
  scene.background = Eigen::Vector3f(1, 1, 1);
  if (!emptyBox(fig.crop)) {
    scene.use_clip_box = true;
    scene.clip_box = fig.crop;
  }
  // Obstacles (inset so the points on them show), height-tinted like the world renders.
  const Eigen::Vector3f obstacle_color(0.62f, 0.66f, 0.74f);
  DrawItem obstacles;
  obstacles.mesh = meshCsg(inset(fig.world.geometry, fig.obstacle_inset_m));
  obstacles.color = Eigen::Vector3f(0.50f, 0.55f, 0.64f);
  obstacles.color_top = Eigen::Vector3f(0.78f, 0.80f, 0.85f);
  obstacles.height_tint = true;
  const Aabb in = fig.world.interior();
  obstacles.z_range_m =
      Eigen::Vector2f(static_cast<float>(in.min.z()), static_cast<float>(in.max.z()));
  scene.items.push_back(std::move(obstacles));
  // Points by weight bin (one draw item per colour).
  constexpr int kBins = 48;
  std::vector<DrawItem> bins(kBins + 1);
  const V3 cube(fig.point_size_m, fig.point_size_m, fig.point_size_m);
  for (size_t i = 0; i < fig.points_m.size(); ++i) {
    if (crop && !fig.crop.contains(fig.points_m[i])) continue;
    const float w = i < fig.weights.size() ? fig.weights[i] : 0.f;
    const int b =
        w > 0.f && wmax > 0.f ? 1 + std::min(kBins - 1, static_cast<int>(w / wmax * kBins)) : 0;
    bins[b].mesh.append(meshBox(fig.points_m[i], cube));
  }
  for (int b = 0; b <= kBins; ++b) {
    if (bins[b].mesh.empty()) continue;
    bins[b].color = b == 0 ? kZeroWeightColor : scanWeightColor((b - 0.5f) / kBins * wmax, wmax);
    bins[b].crease_deg = 10;
    bins[b].clip = false;
    scene.items.push_back(std::move(bins[b]));
  }
  const Eigen::Vector3f robot_color(1.0f, 0.45f, 0.0f), goal_color(1.0f, 0.80f, 0.0f);
  DrawItem robot;
  robot.mesh = meshSphere(fig.robot_m, fig.robot_radius_m, 3);
  robot.color = robot_color;
  robot.clip = false;
  robot.xray_alpha = 0.5f;
  scene.items.push_back(std::move(robot));
  if (fig.draw_goal) {
    DrawItem goal;
    goal.mesh = meshSphere(fig.goal_m, 0.7 * fig.robot_radius_m, 3);
    goal.color = goal_color;
    goal.clip = false;
    goal.xray_alpha = 0.7f;
    scene.items.push_back(std::move(goal));
  }
  // Scale: horizontal range rings around the robot every `ring_step_m` inside the view.
  std::vector<double> rings;
  if (fig.ring_step_m > 0)
    for (double r = fig.ring_step_m;
         r + (fig.robot_m - centre).norm() <= view_r - 0.02 && rings.size() < 8;
         r += fig.ring_step_m)
      rings.push_back(r);
  for (double r : rings) {
    DrawItem ring;
    ring.mesh = meshRing(fig.robot_m, r, 0.012, 160, 6);
    ring.color = kRingColor;
    ring.clip = false;
    ring.xray_alpha = 0.35f;
    scene.items.push_back(std::move(ring));
  }
  double longest = 0;
  for (const FigureArrow& a : fig.arrows) longest = std::max(longest, a.vector.norm());
  const double scale = fig.arrow_scale > 0 ? fig.arrow_scale : (longest > 0 ? 1.6 / longest : 1);
  if (arrow_scale_used) *arrow_scale_used = scale;
  const double thick = 0.65;  // arrow proportions for the 2.5 m view
  for (const FigureArrow& a : fig.arrows) {
    DrawItem item;
    item.mesh = meshArrow(a.origin_m, a.origin_m + scale * a.vector, 0.035 * thick, 0.09 * thick,
                          0.28 * thick);
    if (item.mesh.empty()) continue;
    item.color = a.color;
    item.clip = false;
    item.xray_alpha = 0.7f;
    scene.items.push_back(std::move(item));
  }
  OffscreenRenderer renderer(lay.view_w, height, samples);
  const Image view = renderer.render(scene, camera, Shading{});
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.assign(static_cast<size_t>(width) * height * 4, 255);
  for (int y = 0; y < height; ++y)
    std::copy(view.rgba.begin() + static_cast<size_t>(y) * view.width * 4,
              view.rgba.begin() + static_cast<size_t>(y + 1) * view.width * 4,
              img.rgba.begin() + (static_cast<size_t>(y) * width + lay.view_x) * 4);
  // The view's frame: what the view cuts off ends at a drawn border, not at a bare line in the
  // white page.
  const auto frame = [&](int x, int y) {
    uint8_t* p = &img.rgba[(static_cast<size_t>(y) * width + x) * 4];
    p[0] = p[1] = p[2] = kFrameGrey;
  };
  for (int y = 0; y < height; ++y) {
    frame(lay.view_x, y);
    frame(lay.view_x + lay.view_w - 1, y);
  }
  for (int x = lay.view_x; x < lay.view_x + lay.view_w; ++x) {
    frame(x, 0);
    frame(x, height - 1);
  }

  // Legend: title lines, robot, goal, obstacles, arrows, zero-weight points.
  std::vector<LegendEntry> legend;
  for (const std::string& t : fig.title) legend.push_back({t, Eigen::Vector3f(1, 1, 1)});
  legend.push_back({"robot", robot_color});
  if (fig.draw_goal) legend.push_back({"goal", goal_color});
  legend.push_back({"obstacles at scan time", obstacle_color});
  for (const FigureArrow& a : fig.arrows) legend.push_back({a.label, a.color});
  legend.push_back({"arrows: 1 m = " + fmt3(1.0 / scale) + " m/s^2", Eigen::Vector3f(1, 1, 1)});
  legend.push_back({"point, weight 0 (beyond r)", kZeroWeightColor});
  legend.push_back({"point, weight > 0 (bar)", scanWeightColor(0.6f, 1.f)});
  if (!rings.empty()) {
    std::string radii;
    for (double r : rings) radii += (radii.empty() ? "" : ", ") + fmt3(r);
    legend.push_back({"rings: " + radii + " m from robot", kRingColor});
  }
  Image panel;  // the legend drawn into the left panel only (it wraps to the panel's width)
  panel.width = lay.legend_w;
  panel.height = height;
  panel.rgba.assign(static_cast<size_t>(panel.width) * height * 4, 255);
  drawLegend(panel, legend);
  for (int y = 0; y < height; ++y)
    std::copy(panel.rgba.begin() + static_cast<size_t>(y) * panel.width * 4,
              panel.rgba.begin() + static_cast<size_t>(y + 1) * panel.width * 4,
              img.rgba.begin() + static_cast<size_t>(y) * width * 4);

  // Colour bar: ramp from 0 (bottom) to wmax (top), ticks at 0, 1/2, 1, label above.
  const int s = figureScale(width);
  const Eigen::Vector3f black(0, 0, 0);
  for (int y = 0; y < lay.bar_h; ++y) {
    const float w =
        wmax * static_cast<float>(lay.bar_h - 1 - y) / static_cast<float>(lay.bar_h - 1);
    fillRect(img, lay.bar_x, lay.bar_y + y, lay.bar_w, 1,
             scanWeightColor(std::max(w, 1e-30f), wmax), 1.f);
  }
  fillRect(img, lay.bar_x - s, lay.bar_y - s, lay.bar_w + 2 * s, s, black, 1.f);  // frame
  fillRect(img, lay.bar_x - s, lay.bar_y + lay.bar_h, lay.bar_w + 2 * s, s, black, 1.f);
  fillRect(img, lay.bar_x - s, lay.bar_y, s, lay.bar_h, black, 1.f);
  fillRect(img, lay.bar_x + lay.bar_w, lay.bar_y, s, lay.bar_h, black, 1.f);
  for (int k = 0; k <= 2; ++k) {
    const int y = lay.bar_y + lay.bar_h - 1 - k * (lay.bar_h - 1) / 2;
    fillRect(img, lay.bar_x + lay.bar_w, y, 5 * s, s, black, 1.f);
    drawText(img, lay.bar_x + lay.bar_w + 7 * s, y - textHeight(s) / 2, fmt3(wmax * k / 2.0), s);
  }
  // The bar's label above it, wrapped at spaces to the panel right of the view (the layout
  // makes the panel as wide as the longest word), so no line reaches the image's edge.
  const int label_x0 = lay.view_x + lay.view_w + 4 * s;
  const std::vector<std::string> lines = wrapWords(fig.weight_label, width - 4 * s - label_x0, s);
  for (size_t i = 0; i < lines.size(); ++i) {
    const int lx = std::max(label_x0, std::min(lay.bar_x, width - textWidth(lines[i], s) - 12 * s));
    const int ly = lay.bar_y - static_cast<int>(lines.size() - i) * (textHeight(s) + 4 * s) - 4 * s;
    drawText(img, lx, ly, lines[i], s);
  }
  return img;
}

}  // namespace rmpbench
