#pragma once
// Private: the only interface to the CGAL translation unit (csg_mesh_cgal.cpp), so CGAL's slow
// headers are compiled exactly once.
#include <string>
#include <vector>

#include "rmpbench/render/mesh.h"
#include "rmpbench/worlds/csg.h"

namespace rmpbench::detail {

/// Applies `op` (Union, Intersection, or Difference = first minus the rest) to closed,
/// outward-oriented, non-self-intersecting solids with CGAL corefinement. On success stores a
/// closed triangle mesh in `out` and returns true; otherwise returns false with the reason in
/// `error` (never throws).
bool cgalBoolean(CsgOp op, const std::vector<TriangleMesh>& operands, TriangleMesh& out,
                 std::string& error);

}  // namespace rmpbench::detail
