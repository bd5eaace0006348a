// CSG tree walk for meshing, and the marching-tetrahedra fallback for boolean nodes.
#include "rmpbench/render/csg_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "csg_mesh_cgal.h"
#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {

TriangleMesh meshPrimitive(const CsgNode& node, const CsgMeshOptions& options) {
  return node.op == CsgOp::Sphere
             ? meshSphere(node.center_m, node.radius_m, options.sphere_subdivisions)
             : meshBox(node.center_m, node.size_m);
}

const char* opName(CsgOp op) {
  switch (op) {
    case CsgOp::Union:
      return "union";
    case CsgOp::Intersection:
      return "intersection";
    case CsgOp::Difference:
      return "difference";
    default:
      return "primitive";
  }
}

}  // namespace

TriangleMesh meshCsgSolid(const CsgNode& node, const CsgMeshOptions& options,
                          CsgMeshReport* report) {
  if (node.isPrimitive()) return meshPrimitive(node, options);
  if (node.children.empty()) return {};
  if (node.children.size() == 1) return meshCsgSolid(node.children[0], options, report);
  std::string reason = "CGAL disabled";
  if (options.use_cgal) {
    std::vector<TriangleMesh> operands;
    operands.reserve(node.children.size());
    for (const auto& c : node.children) operands.push_back(meshCsgSolid(c, options, report));
    TriangleMesh out;
    if (detail::cgalBoolean(node.op, operands, out, reason)) {
      if (report) ++report->cgal_nodes;
      return out;
    }
  }
  if (report) {
    ++report->fallback_nodes;
    report->messages.push_back(std::string(opName(node.op)) + " node of " +
                               std::to_string(node.primitiveCount()) +
                               " primitives meshed by marching tetrahedra: " + reason);
  }
  return meshCsgByGrid(node, options.fallback_voxel_m);
}

TriangleMesh meshCsg(const CsgNode& node, const CsgMeshOptions& options, CsgMeshReport* report) {
  if (node.isPrimitive()) return meshPrimitive(node, options);
  if (node.op != CsgOp::Union) return meshCsgSolid(node, options, report);
  TriangleMesh soup;  // overlapping closed parts: a depth-tested render shows their union
  for (const auto& c : node.children) soup.append(meshCsg(c, options, report));
  return soup;
}

TriangleMesh meshCsgByGrid(const CsgNode& node, double voxel_m) {
  if (!(voxel_m > 0.0) || !std::isfinite(voxel_m))
    throw InputError("meshCsgByGrid: voxel size must be positive and finite");
  const Aabb b = node.bounds();
  const Eigen::Vector3d lo = b.min.array() - voxel_m;
  const Eigen::Vector3d ext = (b.max - b.min).array() + 2.0 * voxel_m;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(ext[a] / voxel_m)));
  const double cells = static_cast<double>(n[0]) * n[1] * n[2];
  if (cells > 2e8)
    throw ResourceError("meshCsgByGrid: " + std::to_string(static_cast<long long>(cells)) +
                        " cells at voxel " + std::to_string(voxel_m) + " m is too many");
  const int sx = n[0] + 1, sy = n[1] + 1, sz = n[2] + 1;
  auto gid = [&](int i, int j, int k) { return (static_cast<size_t>(i) * sy + j) * sz + k; };
  auto pos = [&](int i, int j, int k) {
    return Eigen::Vector3d(lo.x() + i * voxel_m, lo.y() + j * voxel_m, lo.z() + k * voxel_m);
  };
  std::vector<double> f(static_cast<size_t>(sx) * sy * sz);
  for (int i = 0; i < sx; ++i)
    for (int j = 0; j < sy; ++j)
      for (int k = 0; k < sz; ++k) f[gid(i, j, k)] = node.signedDistance(pos(i, j, k));

  TriangleMesh m;
  std::unordered_map<uint64_t, uint32_t> edge_vertex;
  const uint64_t total = f.size();
  std::vector<Eigen::Vector3d> sample_pos(8);
  // Crossing vertex on the edge between samples a (inside, f <= 0) and b (outside), shared by key.
  auto crossing = [&](size_t a, size_t b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb) {
    const uint64_t key = std::min<uint64_t>(a, b) * total + std::max<uint64_t>(a, b);
    const auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const double fa = f[a], fb = f[b];
    const double t = fa == fb ? 0.5 : std::clamp(fa / (fa - fb), 0.0, 1.0);
    m.vertices_m.push_back(pa + t * (pb - pa));
    const auto id = static_cast<uint32_t>(m.vertices_m.size() - 1);
    edge_vertex.emplace(key, id);
    return id;
  };
  // Freudenthal split of a cube into 6 tetrahedra around the 0–7 diagonal (corner bits: x=1,
  // y=2, z=4); neighbouring cubes split shared faces identically, so the surface is closed.
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                  {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  // Orientation is combinatorial (from the sign of the non-degenerate tetrahedron), so
  // degenerate crossings (a sample exactly on the surface) cannot break the closed surface.
  auto orient = [&](int a, int b, int c, int d) {
    return (sample_pos[b] - sample_pos[a])
               .cross(sample_pos[c] - sample_pos[a])
               .dot(sample_pos[d] - sample_pos[a]) > 0;
  };
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c, bool flip) {
    m.triangles.push_back(flip ? std::array<uint32_t, 3>{a, c, b}
                               : std::array<uint32_t, 3>{a, b, c});
  };
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        size_t g[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          g[c] = gid(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          (f[g[c]] <= 0 ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        for (int c = 0; c < 8; ++c)
          sample_pos[c] = pos(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        for (const auto& tet : kTets) {
          int in[4], out[4], ni = 0, no = 0;
          for (int v : tet) (f[g[v]] <= 0 ? in[ni++] : out[no++]) = v;
          if (ni == 0 || no == 0) continue;
          auto x = [&](int a, int b) { return crossing(g[a], g[b], sample_pos[a], sample_pos[b]); };
          if (ni == 1) {  // normal away from the lone inside vertex
            emit(x(in[0], out[0]), x(in[0], out[1]), x(in[0], out[2]),
                 !orient(in[0], out[0], out[1], out[2]));
          } else if (no == 1) {  // normal towards the lone outside vertex
            emit(x(in[0], out[0]), x(in[1], out[0]), x(in[2], out[0]),
                 orient(out[0], in[0], in[1], in[2]));
          } else {  // 2 + 2: a quad through four edges, in cyclic order
            const uint32_t e0 = x(in[0], out[0]), e1 = x(in[0], out[1]), e2 = x(in[1], out[1]),
                           e3 = x(in[1], out[0]);
            const bool flip = !orient(in[0], in[1], out[0], out[1]);
            emit(e0, e1, e2, flip);
            emit(e0, e2, e3, flip);
          }
        }
      }
  return m;
}

}  // namespace rmpbench
