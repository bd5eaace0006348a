// Off-screen rendering: a sphere from a known camera against the analytic projected disc, PNG
// round trips decoded independently with libpng, error handling, and a world scene smoke test.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "rmpbench/core/error.h"
#include "rmpbench/render/image.h"
#include "rmpbench/render/renderer.h"
#include "rmpbench/render/world_scene.h"

namespace rmpbench {
namespace {

/// Creates the renderer or fails the test loudly: llvmpipe must work on every build machine.
std::unique_ptr<OffscreenRenderer> makeRenderer(int w, int h, int samples) {
  try {
    return std::make_unique<OffscreenRenderer>(w, h, samples);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "OSMesa could not create a GL 4.5 core context on this machine: " << e.what();
    return nullptr;
  }
}

/// Decodes PNG bytes to RGBA8 with libpng's simplified API (independent of encodePng).
Image decodePng(const std::string& bytes) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()))
    throw std::runtime_error(std::string("libpng: ") + img.message);
  img.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgba.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr))
    throw std::runtime_error(std::string("libpng: ") + img.message);
  return out;
}

const Eigen::Vector3f kSphereColor(0.8f, 0.4f, 0.2f);
const std::array<uint8_t, 4> kSpherePixel = {204, 102, 51, 255};  // round(255·colour)
const std::array<uint8_t, 4> kBackgroundPixel = {0, 0, 0, 255};

struct SphereShot {
  Image image;
  double expected_fraction;  ///< analytic projected disc area / image area
};

/// Sphere of radius 1 at the origin, seen from 5 m with a 40° field of view, flat colour,
/// one sample per pixel (exact pixel-centre coverage).
SphereShot renderSphere(OffscreenRenderer& r) {
  Scene scene;
  scene.background = Eigen::Vector3f::Zero();
  DrawItem item;
  item.mesh = meshSphere(Eigen::Vector3d::Zero(), 1.0, 5);
  item.color = kSphereColor;
  scene.items.push_back(item);
  Camera cam;
  cam.target_m = Eigen::Vector3d::Zero();
  cam.azimuth_deg = 30;
  cam.elevation_deg = 20;
  cam.distance_m = 5.0;
  cam.fov_y_deg = 40.0;
  Shading flat;
  flat.ambient = 1.0f;
  flat.diffuse = 0.0f;
  SphereShot shot{r.render(scene, cam, flat), 0.0};
  // The silhouette is a cone of half-angle asin(R/d); on the image plane a disc of NDC radius
  // tan(asin(R/d)) / tan(fov/2), and the square image spans NDC area 4.
  const double rho = std::tan(std::asin(1.0 / 5.0)) / std::tan(20.0 * M_PI / 180.0);
  shot.expected_fraction = M_PI * rho * rho / 4.0;
  return shot;
}

TEST(Renderer, ContextIsGl45CoreOnLlvmpipe) {
  auto r = makeRenderer(64, 64, 4);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->glVersion().rfind("4.", 0), 0u) << r->glVersion();
  EXPECT_GE(r->samples(), 1);
  std::printf("GL_VERSION %s | GL_RENDERER %s | MSAA %d\n", r->glVersion().c_str(),
              r->glRenderer().c_str(), r->samples());
}

TEST(Renderer, SphereCentreCornerAndProjectedArea) {
  auto r = makeRenderer(256, 256, 1);
  ASSERT_TRUE(r);
  const SphereShot shot = renderSphere(*r);
  const Image& img = shot.image;
  ASSERT_EQ(img.width, 256);
  ASSERT_EQ(img.rgba.size(), 256u * 256u * 4u);
  EXPECT_EQ(img.pixel(128, 128), kSpherePixel);
  EXPECT_EQ(img.pixel(0, 0), kBackgroundPixel);
  EXPECT_EQ(img.pixel(255, 255), kBackgroundPixel);
  long sphere = 0, other = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      if (p == kSpherePixel) {
        ++sphere;
      } else if (p != kBackgroundPixel) {
        ++other;
      }
    }
  EXPECT_EQ(other, 0) << "flat shading with one sample must give exactly two colours";
  const double fraction = static_cast<double>(sphere) / (img.width * img.height);
  std::printf("sphere pixel fraction %.5f, analytic %.5f (%+.3f %%)\n", fraction,
              shot.expected_fraction, 100.0 * (fraction / shot.expected_fraction - 1.0));
  // Tolerance 1 % relative: the level-5 icosphere silhouette is inscribed (≈0.05 % smaller),
  // and pixel-centre sampling of a ~72 px radius disc errs by well under 0.5 %.
  EXPECT_NEAR(fraction, shot.expected_fraction, 0.01 * shot.expected_fraction)
      << "sphere pixels " << sphere;
}

TEST(Renderer, MultisamplingKeepsCentreAndBlendsEdges) {
  auto r = makeRenderer(128, 128, 4);
  ASSERT_TRUE(r);
  const SphereShot shot = renderSphere(*r);
  EXPECT_EQ(shot.image.pixel(64, 64), kSpherePixel);
  EXPECT_EQ(shot.image.pixel(0, 0), kBackgroundPixel);
  if (r->samples() > 1) {
    long blended = 0;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) {
        const auto p = shot.image.pixel(x, y);
        blended += p != kSpherePixel && p != kBackgroundPixel;
      }
    EXPECT_GT(blended, 100);  // the silhouette (~2π·36 px) is antialiased
  }
}

TEST(Renderer, PngRoundTripMatchesFramebuffer) {
  auto r = makeRenderer(200, 120, 4);  // non-square: catches row/column mix-ups
  ASSERT_TRUE(r);
  const Image img = renderSphere(*r).image;
  const Image back = decodePng(encodePng(img));
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgba, img.rgba);

  char dir_template[] = "/tmp/rmpb_render_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string path = std::string(dir_template) + "/sphere.png";
  writePng(path, img);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(decodePng(ss.str()).rgba, img.rgba);
  std::remove(path.c_str());
  rmdir(dir_template);
}

TEST(Renderer, PngKeepsAlphaWhenNotOpaque) {
  Image img;
  img.width = 3;
  img.height = 2;
  img.rgba = {255, 0,  0,  255, 0,  255, 0,  128, 0,  0,   255, 0,
              10,  20, 30, 40,  50, 60,  70, 80,  90, 100, 110, 255};
  EXPECT_EQ(decodePng(encodePng(img)).rgba, img.rgba);
  Image bad = img;
  bad.rgba.pop_back();
  EXPECT_THROW(encodePng(bad), InputError);
}

TEST(Renderer, BadSizesAndCamerasAreInputErrors) {
  EXPECT_THROW(OffscreenRenderer(0, 10), InputError);
  EXPECT_THROW(OffscreenRenderer(10, 100000), InputError);
  EXPECT_THROW(OffscreenRenderer(10, 10, 0), InputError);
  auto r = makeRenderer(16, 16, 1);
  ASSERT_TRUE(r);
  Camera cam;
  cam.distance_m = -1;
  EXPECT_THROW(r->render(Scene{}, cam), InputError);
  cam = Camera{};
  cam.elevation_deg = 90;
  EXPECT_THROW(r->render(Scene{}, cam), InputError);
}

TEST(Renderer, WorldSceneShowsStartGoalAndTrajectory) {
  World w;
  w.bounds = Aabb{Eigen::Vector3d::Zero(), Eigen::Vector3d(10.4, 10.4, 10.4)};
  w.wall_thickness_m = 0.2;
  w.start_m = Eigen::Vector3d(1, 1, 1);
  w.goal_m = Eigen::Vector3d(9, 9, 9);
  w.geometry = CsgNode::combine(
      CsgOp::Union,
      {CsgNode::sphere(Eigen::Vector3d(5, 5, 5), 1.0),
       CsgNode::combine(CsgOp::Difference,
                        {CsgNode::box(Eigen::Vector3d(3, 7, 3), Eigen::Vector3d(2, 2, 2)),
                         CsgNode::sphere(Eigen::Vector3d(4, 8, 4), 1.0)})});
  CsgMeshReport report;
  WorldSceneOptions o;
  o.endpoint_radius_m = 0.6;
  const Scene scene = buildWorldScene(
      w, {{"line", {w.start_m, Eigen::Vector3d(5, 2, 5), w.goal_m}, trajectoryColor(0)}}, o,
      &report);
  EXPECT_EQ(report.cgal_nodes, 1);
  auto r = makeRenderer(160, 160, 4);
  ASSERT_TRUE(r);
  const Image img = r->render(scene, defaultCamera(w));
  long green = 0, red = 0, white = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      green += p[1] > 120 && p[0] < 80 && p[2] < 80;
      red += p[0] > 120 && p[1] < 60 && p[2] < 60;
      white += p[0] == 255 && p[1] == 255 && p[2] == 255;
    }
  EXPECT_GT(green, 10) << "start sphere not visible";
  EXPECT_GT(red, 10) << "goal / trajectory not visible";
  EXPECT_GT(white, img.width * img.height / 5) << "background should dominate";
}

}  // namespace
}  // namespace rmpbench
