#pragma once
/// Indexed triangle meshes for rendering and CSG: primitive tessellation, trajectory tubes, and
/// the solid checks the tests rely on (volume by the divergence theorem, closedness).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace rmpbench {

/// Triangles over shared vertices; counter-clockwise seen from outside (outward normals).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_m;         ///< positions, metres
  std::vector<std::array<uint32_t, 3>> triangles;  ///< vertex indices, CCW from outside

  bool empty() const { return triangles.empty(); }
  /// Appends `other` (indices shifted); the result is a soup of both, not a boolean union.
  void append(const TriangleMesh& other);
};

/// Icosphere: an icosahedron subdivided `subdivisions` times (20·4^s triangles), vertices on
/// the sphere. Closed and manifold.
TriangleMesh meshSphere(const Eigen::Vector3d& center_m, double radius_m, int subdivisions = 3);
/// Axis-aligned box (full side lengths `size_m`): 8 vertices, 12 triangles. Closed.
TriangleMesh meshBox(const Eigen::Vector3d& center_m, const Eigen::Vector3d& size_m);
/// Tube of `radius_m` along a polyline (parallel-transported frame, `sides` around), capped at
/// both ends; consecutive duplicate points are skipped. Empty for fewer than 2 distinct points.
TriangleMesh meshTube(const std::vector<Eigen::Vector3d>& path_m, double radius_m, int sides = 8);

/// Enclosed volume by the divergence theorem (Σ p0·(p1×p2)/6): exact for a closed, outward
/// oriented mesh; m³.
double meshVolume(const TriangleMesh& mesh);
/// True if every directed edge appears exactly once and its reverse exactly once (closed,
/// consistently oriented, edge-manifold).
bool meshIsClosed(const TriangleMesh& mesh);

}  // namespace rmpbench
