#pragma once
/// Meshing CSG trees for rendering. Primitives are tessellated directly; a union is the soup of
/// its children (overlaps are invisible in a depth-tested render); intersection and difference
/// nodes are computed as closed solids with CGAL corefinement booleans, falling back to
/// marching tetrahedra of the node's signed distance sampled on a grid when CGAL fails.
#include <string>
#include <vector>

#include "rmpbench/render/mesh.h"
#include "rmpbench/worlds/csg.h"

namespace rmpbench {

/// How to mesh a CSG tree.
struct CsgMeshOptions {
  int sphere_subdivisions = 3;     ///< icosphere level of sphere leaves (20·4^s triangles)
  bool use_cgal = true;            ///< false = always use the grid fallback for booleans
  double fallback_voxel_m = 0.05;  ///< sample spacing of the marching-tetrahedra fallback, > 0
};

/// What happened while meshing (for logs and tests).
struct CsgMeshReport {
  int cgal_nodes = 0;                 ///< boolean nodes computed by CGAL
  int fallback_nodes = 0;             ///< boolean nodes meshed by the grid fallback
  std::vector<std::string> messages;  ///< one line per fallback, naming the reason
};

/// Mesh of `node` for rendering (a soup of closed parts; see the file comment).
TriangleMesh meshCsg(const CsgNode& node, const CsgMeshOptions& options = {},
                     CsgMeshReport* report = nullptr);
/// Closed, outward-oriented solid mesh of `node` (unions are computed as booleans too).
TriangleMesh meshCsgSolid(const CsgNode& node, const CsgMeshOptions& options = {},
                          CsgMeshReport* report = nullptr);
/// Marching tetrahedra of node.signedDistance sampled on a grid of spacing `voxel_m` over the
/// node's bounds (plus one sample of margin): closed and outward-oriented, vertices shared by
/// edge. The surface error is about the sample spacing.
TriangleMesh meshCsgByGrid(const CsgNode& node, double voxel_m);

}  // namespace rmpbench
