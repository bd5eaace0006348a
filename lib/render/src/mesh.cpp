// Primitive tessellation and solid checks for rendering meshes.
#include "rmpbench/render/mesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>

#include "rmpbench/core/error.h"

namespace rmpbench {

void TriangleMesh::append(const TriangleMesh& other) {
  const auto base = static_cast<uint32_t>(vertices_m.size());
  vertices_m.insert(vertices_m.end(), other.vertices_m.begin(), other.vertices_m.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

TriangleMesh meshSphere(const Eigen::Vector3d& center_m, double radius_m, int subdivisions) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m))
    throw InputError("meshSphere: radius must be positive and finite");
  if (subdivisions < 0 || subdivisions > 7)
    throw InputError("meshSphere: subdivisions must be in [0, 7]");
  // Unit icosahedron; triangles are re-oriented outward below, so the table order is free.
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                    {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                    {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const auto id = static_cast<uint32_t>(v.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<uint32_t, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& t : f) {
      const uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                     ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f.swap(next);
  }
  TriangleMesh m;
  m.vertices_m.reserve(v.size());
  for (const auto& p : v) m.vertices_m.push_back(center_m + radius_m * p);
  for (auto t : f) {
    const Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    if (n.dot(v[t[0]] + v[t[1]] + v[t[2]]) < 0) std::swap(t[1], t[2]);
    m.triangles.push_back(t);
  }
  return m;
}

TriangleMesh meshBox(const Eigen::Vector3d& center_m, const Eigen::Vector3d& size_m) {
  if (!((size_m.array() > 0.0).all() && size_m.allFinite()))
    throw InputError("meshBox: sizes must be positive and finite");
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * size_m;
  for (int i = 0; i < 8; ++i)  // bit 0 = x, bit 1 = y, bit 2 = z
    m.vertices_m.push_back(center_m + Eigen::Vector3d((i & 1) ? h.x() : -h.x(),
                                                      (i & 2) ? h.y() : -h.y(),
                                                      (i & 4) ? h.z() : -h.z()));
  // Each face as a CCW quad seen from outside.
  const uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

namespace {
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& t) {
  const Eigen::Vector3d a =
      std::abs(t.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (a - a.dot(t) * t).normalized();
}
}  // namespace

TriangleMesh meshTube(const std::vector<Eigen::Vector3d>& path_m, double radius_m, int sides) {
  if (!(radius_m > 0.0)) throw InputError("meshTube: radius must be positive");
  if (sides < 3) throw InputError("meshTube: sides must be >= 3");
  std::vector<Eigen::Vector3d> p;
  for (const auto& q : path_m)
    if (q.allFinite() && (p.empty() || (q - p.back()).norm() > 1e-9)) p.push_back(q);
  TriangleMesh m;
  if (p.size() < 2) return m;
  const size_t n = p.size();
  std::vector<Eigen::Vector3d> tangent(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d in = i > 0 ? (p[i] - p[i - 1]).normalized() : Eigen::Vector3d::Zero();
    const Eigen::Vector3d out =
        i + 1 < n ? (p[i + 1] - p[i]).normalized() : Eigen::Vector3d::Zero();
    Eigen::Vector3d t = in + out;
    tangent[i] = t.norm() > 1e-9 ? t.normalized() : out.norm() > 0 ? out : in;
  }
  Eigen::Vector3d normal = anyPerpendicular(tangent[0]);
  const auto s = static_cast<uint32_t>(sides);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& t = tangent[i];
    normal -= normal.dot(t) * t;  // parallel transport: the frame twists as little as possible
    normal = normal.norm() > 1e-9 ? normal.normalized() : anyPerpendicular(t);
    const Eigen::Vector3d binormal = t.cross(normal);
    // Miter at a bend: the ring lies in the bisecting plane, stretched by 1/cos(θ/2) along the
    // bend so both adjacent straight pieces keep their full radius (stretch capped at 4).
    Eigen::Vector3d miter_dir = Eigen::Vector3d::Zero();
    double stretch = 1.0;
    if (i > 0 && i + 1 < n) {
      const Eigen::Vector3d out = (p[i + 1] - p[i]).normalized();
      const Eigen::Vector3d axis = (p[i] - p[i - 1]).normalized().cross(out);
      if (axis.norm() > 1e-9) {
        miter_dir = t.cross(axis.normalized());
        stretch = 1.0 / std::max(0.25, t.dot(out));
      }
    }
    for (uint32_t k = 0; k < s; ++k) {
      const double a = 2.0 * M_PI * k / s;
      Eigen::Vector3d o = radius_m * (std::cos(a) * normal + std::sin(a) * binormal);
      o += (stretch - 1.0) * o.dot(miter_dir) * miter_dir;
      m.vertices_m.push_back(p[i] + o);
    }
  }
  for (uint32_t i = 0; i + 1 < n; ++i)
    for (uint32_t k = 0; k < s; ++k) {
      const uint32_t a = i * s + k, b = i * s + (k + 1) % s, c = a + s, d = b + s;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({b, d, c});
    }
  const auto first = static_cast<uint32_t>(m.vertices_m.size());
  m.vertices_m.push_back(p.front());
  m.vertices_m.push_back(p.back());
  const auto last_ring = static_cast<uint32_t>((n - 1) * s);
  for (uint32_t k = 0; k < s; ++k) {
    m.triangles.push_back({first, (k + 1) % s, k});
    m.triangles.push_back({first + 1, last_ring + k, last_ring + (k + 1) % s});
  }
  return m;
}

double meshVolume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles)
    six_v += mesh.vertices_m[t[0]].dot(mesh.vertices_m[t[1]].cross(mesh.vertices_m[t[2]]));
  return six_v / 6.0;
}

bool meshIsClosed(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  auto key = [](uint32_t a, uint32_t b) { return (static_cast<uint64_t>(a) << 32) | b; };
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e)
      if (++directed[key(t[e], t[(e + 1) % 3])] > 1) return false;
  for (const auto& [k, count] : directed) {
    (void)count;
    const auto a = static_cast<uint32_t>(k >> 32), b = static_cast<uint32_t>(k & 0xffffffffu);
    if (!directed.count(key(b, a))) return false;
  }
  return true;
}

}  // namespace rmpbench
