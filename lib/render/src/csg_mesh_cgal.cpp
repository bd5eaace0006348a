// The one translation unit that includes CGAL (its headers compile slowly): corefinement
// booleans on Surface_mesh with the exact-predicates / inexact-constructions kernel. Inputs are
// validated (closed, bounding a volume, no self-intersection) before each step, so chained
// operations whose rounded output is invalid are reported instead of producing garbage.
#include "csg_mesh_cgal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <exception>
#include <unordered_map>

namespace rmpbench::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

Mesh toCgal(const TriangleMesh& m) {
  Mesh out;
  std::vector<Mesh::Vertex_index> ids;
  ids.reserve(m.vertices_m.size());
  for (const auto& p : m.vertices_m)
    ids.push_back(out.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : m.triangles) out.add_face(ids[t[0]], ids[t[1]], ids[t[2]]);
  return out;
}

TriangleMesh fromCgal(Mesh& m) {
  m.collect_garbage();
  TriangleMesh out;
  out.vertices_m.reserve(m.number_of_vertices());
  for (const auto v : m.vertices()) {
    const auto& p = m.point(v);
    out.vertices_m.emplace_back(p.x(), p.y(), p.z());
  }
  for (const auto f : m.faces()) {
    std::array<uint32_t, 3> t{};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k < 3) t[k] = static_cast<uint32_t>(v.idx());
      ++k;
    }
    if (k == 3) out.triangles.push_back(t);
  }
  return out;
}

/// Empty string if `m` is a valid boolean operand, else the reason.
std::string invalidReason(const Mesh& m, const char* what) {
  if (m.is_empty()) return std::string(what) + " is empty";
  if (!CGAL::is_triangle_mesh(m)) return std::string(what) + " is not a triangle mesh";
  if (!CGAL::is_closed(m)) return std::string(what) + " is not closed";
  if (PMP::does_self_intersect(m)) return std::string(what) + " self-intersects";
  if (!PMP::does_bound_a_volume(m)) return std::string(what) + " does not bound a volume";
  return {};
}

}  // namespace

bool cgalBoolean(CsgOp op, const std::vector<TriangleMesh>& operands, TriangleMesh& out,
                 std::string& error) {
  try {
    if (operands.empty()) {
      out = TriangleMesh{};
      return true;
    }
    Mesh acc = toCgal(operands[0]);
    if (error = invalidReason(acc, "operand 0"); !error.empty()) return false;
    for (size_t i = 1; i < operands.size(); ++i) {
      if (acc.is_empty()) break;  // ∅ − X = ∅ ∩ X = ∅ (unions skip empty operands below)
      Mesh rhs = toCgal(operands[i]);
      if (operands[i].empty() && op == CsgOp::Intersection) {
        acc.clear();
        break;
      }
      if (operands[i].empty()) continue;
      if (error = invalidReason(rhs, ("operand " + std::to_string(i)).c_str()); !error.empty())
        return false;
      Mesh result;
      bool ok = false;
      switch (op) {
        case CsgOp::Union:
          ok = PMP::corefine_and_compute_union(acc, rhs, result);
          break;
        case CsgOp::Intersection:
          ok = PMP::corefine_and_compute_intersection(acc, rhs, result);
          break;
        case CsgOp::Difference:
          ok = PMP::corefine_and_compute_difference(acc, rhs, result);
          break;
        default:
          error = "not a boolean node";
          return false;
      }
      if (!ok) {
        error = "corefinement output is not manifold at operand " + std::to_string(i);
        return false;
      }
      acc = std::move(result);
      if (!acc.is_empty())
        if (error = invalidReason(acc, ("result after operand " + std::to_string(i)).c_str());
            !error.empty())
          return false;
    }
    out = fromCgal(acc);
    return true;
  } catch (const std::exception& e) {
    error = std::string("CGAL exception: ") + e.what();
    return false;
  }
}

}  // namespace rmpbench::detail
