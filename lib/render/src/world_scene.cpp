// World scenes: obstacles, floor, arena edges, start/goal and trajectory tubes.
#include "rmpbench/render/world_scene.h"

#include <cmath>

namespace rmpbench {

Scene buildWorldScene(const World& world, const std::vector<Trajectory>& trajectories,
                      const WorldSceneOptions& options, CsgMeshReport* report) {
  Scene scene;
  const Aabb in = world.interior();
  const Eigen::Vector3d ext = in.extent();
  const double scale = std::max(ext.maxCoeff(), 1e-3);

  DrawItem obstacles;
  obstacles.mesh = meshCsg(world.geometry, options.mesh, report);
  obstacles.color = options.obstacle_bottom;
  obstacles.color_top = options.obstacle_top;
  obstacles.height_tint = true;
  obstacles.z_range_m =
      Eigen::Vector2f(static_cast<float>(in.min.z()), static_cast<float>(in.max.z()));
  scene.items.push_back(std::move(obstacles));
  // Obstacles may reach into the walls and beyond; cut them at the interior like the paper's
  // renders of the 10 m perimeter.
  scene.use_clip_box = true;
  scene.clip_box = in;

  if (options.draw_floor) {
    DrawItem floor;
    const double t = 0.004 * scale;
    floor.mesh = meshBox(Eigen::Vector3d(0.5 * (in.min.x() + in.max.x()),
                                         0.5 * (in.min.y() + in.max.y()), in.min.z() - 0.5 * t),
                         Eigen::Vector3d(ext.x(), ext.y(), t));
    floor.color = Eigen::Vector3f(0.80f, 0.80f, 0.78f);
    floor.clip = false;
    scene.items.push_back(std::move(floor));
  }
  if (options.draw_edges) {
    DrawItem edges;
    edges.color = Eigen::Vector3f(0.35f, 0.35f, 0.35f);
    edges.clip = false;
    const double r = 0.0018 * scale;
    for (int axis = 0; axis < 3; ++axis)
      for (int c = 0; c < 4; ++c) {
        Eigen::Vector3d a, b;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        a[axis] = in.min[axis];
        b[axis] = in.max[axis];
        a[u] = b[u] = (c & 1) ? in.max[u] : in.min[u];
        a[v] = b[v] = (c & 2) ? in.max[v] : in.min[v];
        edges.mesh.append(meshTube({a, b}, r, 6));
      }
    scene.items.push_back(std::move(edges));
  }

  DrawItem start, goal;
  start.mesh = meshSphere(world.start_m, options.endpoint_radius_m, 3);
  start.color = kStartColor;
  goal.mesh = meshSphere(world.goal_m, options.endpoint_radius_m, 3);
  goal.color = kGoalColor;
  start.xray_alpha = goal.xray_alpha = options.xray_alpha;
  start.clip = goal.clip = false;
  scene.items.push_back(std::move(start));
  scene.items.push_back(std::move(goal));

  for (const Trajectory& t : trajectories) {
    DrawItem tube;
    tube.mesh = meshTube(t.path_m, options.tube_radius_m, 10);
    tube.color = t.color;
    tube.crease_deg = 60.0;
    tube.xray_alpha = options.xray_alpha;
    tube.clip = false;
    scene.items.push_back(std::move(tube));
  }
  return scene;
}

Camera defaultCamera(const World& world) {
  Camera cam;
  const Aabb in = world.interior();
  cam.target_m = 0.5 * (in.min + in.max);
  cam.target_m.z() -= 0.06 * in.extent().z();      // the floor is visually heavier than the top
  const double radius = 0.5 * in.extent().norm();  // bounding sphere of the arena
  cam.distance_m = 1.02 * radius / std::sin(0.5 * cam.fov_y_deg * M_PI / 180.0);
  return cam;
}

Eigen::Vector3f trajectoryColor(size_t index) {
  static const Eigen::Vector3f kColors[] = {
      {0.85f, 0.05f, 0.05f}, {0.10f, 0.35f, 0.90f}, {0.55f, 0.15f, 0.75f}, {0.05f, 0.60f, 0.60f},
      {0.90f, 0.20f, 0.65f}, {0.45f, 0.30f, 0.10f}, {0.15f, 0.15f, 0.15f}, {0.00f, 0.20f, 0.45f},
      {0.60f, 0.60f, 0.10f}, {0.95f, 0.50f, 0.45f}, {0.35f, 0.70f, 0.95f}, {0.50f, 0.00f, 0.20f}};
  return kColors[index % (sizeof(kColors) / sizeof(kColors[0]))];
}

}  // namespace rmpbench
