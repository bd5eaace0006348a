#pragma once
/// Scenes of worlds (paper Fig. 5): obstacles, a floor and the arena's edges, start (green) and
/// goal (gold) spheres, and trajectories as tubes in colours distinct from both.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "rmpbench/render/csg_mesh.h"
#include "rmpbench/render/renderer.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

/// One path to draw.
struct Trajectory {
  std::string label;                    ///< e.g. "rmp-ray:4096" (for logs)
  std::vector<Eigen::Vector3d> path_m;  ///< positions, metres
  Eigen::Vector3f color = Eigen::Vector3f(0.85f, 0.05f, 0.05f);
};

/// How a world scene looks. Walls are never drawn (they would hide everything); the floor is a
/// thin slab at the bottom of the interior.
struct WorldSceneOptions {
  CsgMeshOptions mesh;             ///< obstacle meshing
  double endpoint_radius_m = 0.3;  ///< start/goal sphere radius
  double tube_radius_m = 0.07;     ///< trajectory tube radius
  float xray_alpha = 0.6f;         ///< opacity of the hidden parts of paths and endpoints (0 = off)
  bool draw_floor = true;
  bool draw_edges = true;  ///< thin tubes along the interior's 12 edges
  Eigen::Vector3f obstacle_bottom = Eigen::Vector3f(0.42f, 0.52f, 0.68f);  ///< colour at floor
  Eigen::Vector3f obstacle_top = Eigen::Vector3f(0.86f, 0.88f, 0.90f);     ///< colour at ceiling
};

/// Builds the scene; meshing problems (CGAL fallbacks) are reported in `report`.
Scene buildWorldScene(const World& world, const std::vector<Trajectory>& trajectories,
                      const WorldSceneOptions& options = {}, CsgMeshReport* report = nullptr);
/// The default view (paper-like isometric view of the arena): looks at the interior's centre
/// from azimuth −62°, elevation 28°, far enough that the whole arena fits a 40° field of view.
Camera defaultCamera(const World& world);
/// Start and goal sphere colours (no trajectory colour is close to either).
inline const Eigen::Vector3f kStartColor{0.10f, 0.75f, 0.15f};
inline const Eigen::Vector3f kGoalColor{1.00f, 0.80f, 0.00f};
/// Distinct trajectory colours (12, then repeating): index 0 is the paper's red, then blue,
/// purple, teal, ...; none is green or gold (start, goal).
Eigen::Vector3f trajectoryColor(size_t index);

}  // namespace rmpbench
