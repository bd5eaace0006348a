#pragma once
/// Off-screen OpenGL rendering (OSMesa, GL 4.5 core profile): Lambert + ambient shading of
/// triangle meshes seen from an orbit camera, depth-tested, multisampled, read back as an Image.
/// No GL header is included here; the GL state lives behind a PIMPL.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "rmpbench/render/image.h"
#include "rmpbench/render/mesh.h"
#include "rmpbench/worlds/csg.h"

namespace rmpbench {

/// A perspective camera orbiting `target_m`: the eye sits at target + distance·(cos el·cos az,
/// cos el·sin az, sin el), z up.
struct Camera {
  Eigen::Vector3d target_m = Eigen::Vector3d(5.2, 5.2, 4.6);  ///< point looked at, metres
  double azimuth_deg = -62.0;                                 ///< around +z from +x
  double elevation_deg = 28.0;  ///< above the xy plane, in (−90, 90)
  double distance_m = 25.0;     ///< eye to target, > 0
  double fov_y_deg = 40.0;      ///< vertical field of view, in (1, 170)

  Eigen::Vector3d eye_m() const;  ///< eye position, metres
  /// Throws InputError naming the bad field.
  void validate() const;
};

/// Lighting: colour · (ambient + diffuse · (key + 0.35 · fill)), Lambert terms from two
/// directional lights fixed relative to the camera (key above-left, fill below-right).
struct Shading {
  float ambient = 0.38f;      ///< >= 0
  float diffuse = 0.62f;      ///< >= 0; 0 with ambient 1 renders flat, exact colours (tests)
  float backface_dim = 0.7f;  ///< light factor of back faces (seen through clip cuts), in [0, 1]
};

/// Something to draw: a mesh and its colour (linear RGB in [0, 1]).
struct DrawItem {
  TriangleMesh mesh;
  Eigen::Vector3f color = Eigen::Vector3f(0.7f, 0.7f, 0.7f);
  /// If set (top colour given), the colour blends from `color` at z_range_m[0] to `color_top`
  /// at z_range_m[1]: a height cue for cluttered worlds.
  bool height_tint = false;
  Eigen::Vector3f color_top = Eigen::Vector3f(1, 1, 1);
  Eigen::Vector2f z_range_m = Eigen::Vector2f(0, 10);
  double crease_deg = 40.0;  ///< normals are smoothed across edges flatter than this
  bool clip = true;          ///< discard fragments outside Scene::clip_box (if the scene has one)
  /// > 0: after the opaque pass, the parts of this (closed) item hidden behind others are drawn
  /// again blended with this opacity, so a trajectory stays visible through clutter.
  float xray_alpha = 0.0f;
};

/// What a render shows.
struct Scene {
  std::vector<DrawItem> items;
  Eigen::Vector3f background = Eigen::Vector3f(1, 1, 1);
  bool cull_backfaces = false;  ///< the paper's Fig. 5 used culling to thin out dense worlds
  bool use_clip_box = false;    ///< clip items with DrawItem::clip to clip_box
  Aabb clip_box;                ///< e.g. the arena's interior: obstacles poking out are cut
};

/// An OSMesa GL 4.5 core context with multisampled framebuffers of a fixed size.
/// Use from one thread at a time (the context is made current on each render).
class OffscreenRenderer {
 public:
  /// InputError if the size is outside [1, 8192] or samples outside [1, 16]; ResourceError if
  /// the OSMesa context or framebuffers cannot be created. `samples` is clamped to what the
  /// driver supports.
  OffscreenRenderer(int width, int height, int samples = 4);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;  // NOTE: owns a GL context and objects.
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders `scene` from `camera`; ResourceError on a GL error.
  Image render(const Scene& scene, const Camera& camera, const Shading& shading = {});
  std::string glVersion() const;   ///< e.g. "4.5 (Core Profile) Mesa 22.3.6"
  std::string glRenderer() const;  ///< e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  int samples() const;             ///< effective MSAA sample count
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmpbench
