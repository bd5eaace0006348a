// Occupancy of voxel centres (docs/method.md §3), rasterized obstacle by obstacle.
//
// The predicate is World::isOccupied at each voxel centre (plus signedDistance <= robot radius
// when inflated), exactly: the same centre coordinates (GridSpec::center), the same wall test
// and the same per-leaf inside tests in the same floating-point expressions, only evaluated where
// they can be true. The per-voxel path is kept as computeOccupancyReference, and the test
// Occupancy.RasterEqualsReference* compares the two bit for bit over generated worlds.
//   - Walls: a centre is occupied unless it lies strictly inside the interior box on every axis;
//     per axis that is one contiguous index range (the centres increase with the index).
//   - Leaves of the root union (unions are flattened, as World does): a sphere is tested over
//     the centres inside its bounding box, a box is the product of three per-axis index sets, an
//     intersection/difference node runs its exact CsgNode::contains over its bounds (bounds()
//     contains the node: World culls with the same box).
//   - Robot radius > 0: World::signedDistance is evaluated only on centres within radius + one
//     voxel of the walls or of a leaf's bounds; elsewhere every term of the minimum exceeds the
//     radius, so the reference's test is false there.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

#include "cancel.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {
namespace {

struct Leaf {
  const CsgNode* node;
  Aabb box;  // bounds, slightly inflated like World's culling boxes
};

void flatten(const CsgNode& n, std::vector<Leaf>& out) {
  if (n.op == CsgOp::Union) {
    for (const CsgNode& c : n.children) flatten(c, out);
    return;
  }
  const Aabb b = n.bounds();
  if ((b.min.array() > b.max.array()).any()) return;  // provably empty (World skips it too)
  const double eps =
      1e-9 * (1.0 + std::max(b.min.cwiseAbs().maxCoeff(), b.max.cwiseAbs().maxCoeff()));
  out.push_back({&n, Aabb{b.min.array() - eps, b.max.array() + eps}});
}

/// Index range [lo, hi) of the sorted coordinates within [a, b] (empty when none).
std::pair<int, int> rangeOf(const std::vector<double>& c, double a, double b) {
  const int lo = static_cast<int>(std::lower_bound(c.begin(), c.end(), a) - c.begin());
  const int hi = static_cast<int>(std::upper_bound(c.begin(), c.end(), b) - c.begin());
  return {lo, std::max(lo, hi)};
}

/// Everything one thread needs to fill the i-slabs [i0, i1).
struct Raster {
  const World& world;
  const GridSpec& grid;
  double robot_radius_m;
  std::array<std::vector<double>, 3> c;         // centre coordinate per index, per axis
  std::array<std::pair<int, int>, 3> interior;  // strictly-inside-the-walls index range per axis
  bool degenerate = false;
  std::vector<Leaf> leaves;
  uint8_t* occ;
  const std::atomic<bool>* cancel;  // MapOptions::cancel (null = never)

  Raster(const World& w, const GridSpec& g, double radius, uint8_t* out,
         const std::atomic<bool>* cancel_flag)
      : world(w), grid(g), robot_radius_m(radius), occ(out), cancel(cancel_flag) {
    const int n[3] = {g.nx, g.ny, g.nz};
    for (int a = 0; a < 3; ++a) {
      c[a].resize(n[a]);
      for (int i = 0; i < n[a]; ++i) {
        // The very expression of GridSpec::center, so the centres are bitwise the reference's.
        const Eigen::Vector3d p = g.center(a == 0 ? i : 0, a == 1 ? i : 0, a == 2 ? i : 0);
        c[a][i] = p[a];
      }
    }
    // World's wall test: occupied unless in_lo < p < in_hi on every axis (and not degenerate).
    const Eigen::Vector3d in_lo = w.bounds.min.array() + w.wall_thickness_m;
    const Eigen::Vector3d in_hi = w.bounds.max.array() - w.wall_thickness_m;
    degenerate = !(in_lo.array() < in_hi.array()).all();
    for (int a = 0; a < 3; ++a) {
      int lo = 0, hi = n[a];
      while (lo < hi && !(c[a][lo] > in_lo[a])) ++lo;
      while (hi > lo && !(c[a][hi - 1] < in_hi[a])) --hi;
      interior[a] = {lo, hi};
      if (lo >= hi) degenerate = true;
    }
    flatten(w.geometry, leaves);
  }

  size_t index(int i, int j, int k) const { return grid.index(i, j, k); }
  /// The cancel test of the raster: per i-plane of the walls and the inflation, per leaf.
  bool stopped() const { return detail::cancelRequested(cancel); }

  void walls(int i0, int i1) const {
    const auto [jlo, jhi] = interior[1];
    const auto [klo, khi] = interior[2];
    for (int i = i0; i < i1 && !stopped(); ++i) {
      const bool in_i = !degenerate && i >= interior[0].first && i < interior[0].second;
      for (int j = 0; j < grid.ny; ++j) {
        uint8_t* row = occ + index(i, j, 0);
        if (!in_i || j < jlo || j >= jhi) {
          std::fill(row, row + grid.nz, uint8_t{1});
          continue;
        }
        std::fill(row, row + klo, uint8_t{1});
        std::fill(row + klo, row + khi, uint8_t{0});
        std::fill(row + khi, row + grid.nz, uint8_t{1});
      }
    }
  }

  /// Index ranges of the leaf's box, clipped to the interior and to the slab [i0, i1).
  bool clip(const Aabb& box, int i0, int i1, std::array<std::pair<int, int>, 3>& r) const {
    for (int a = 0; a < 3; ++a) {
      r[a] = rangeOf(c[a], box.min[a], box.max[a]);
      r[a].first = std::max(r[a].first, interior[a].first);
      r[a].second = std::min(r[a].second, interior[a].second);
    }
    r[0].first = std::max(r[0].first, i0);
    r[0].second = std::min(r[0].second, i1);
    for (int a = 0; a < 3; ++a)
      if (r[a].first >= r[a].second) return false;
    return true;
  }

  void sphere(const CsgNode& n, const std::array<std::pair<int, int>, 3>& r) const {
    // World's test: (p - c).squaredNorm() <= r * r, i.e. (dx² + dy²) + dz² in that order.
    const double r2 = n.radius_m * n.radius_m;
    const Eigen::Vector3d& ctr = n.center_m;
    const int kn = r[2].second - r[2].first;
    double small[256];
    std::vector<double> big(kn > 256 ? kn : 0);
    double* dz2 = kn > 256 ? big.data() : small;
    for (int k = 0; k < kn; ++k) {
      const double dz = c[2][r[2].first + k] - ctr[2];
      dz2[k] = dz * dz;
    }
    for (int i = r[0].first; i < r[0].second; ++i) {
      const double dx = c[0][i] - ctr[0];
      for (int j = r[1].first; j < r[1].second; ++j) {
        const double dy = c[1][j] - ctr[1];
        const double dxy = dx * dx + dy * dy;
        uint8_t* row = occ + index(i, j, r[2].first);
        for (int k = 0; k < kn; ++k) row[k] |= static_cast<uint8_t>(dxy + dz2[k] <= r2);
      }
    }
  }

  void box(const CsgNode& n, const std::array<std::pair<int, int>, 3>& r) const {
    // World's test: |p - c| <= h on every axis, h = 0.5 · size (per axis: a product of ranges).
    const Eigen::Vector3d h = 0.5 * n.size_m;
    std::array<std::pair<int, int>, 3> in;
    for (int a = 0; a < 3; ++a) {
      int lo = r[a].first, hi = r[a].second;
      while (lo < hi && !(std::abs(c[a][lo] - n.center_m[a]) <= h[a])) ++lo;
      while (hi > lo && !(std::abs(c[a][hi - 1] - n.center_m[a]) <= h[a])) --hi;
      if (lo >= hi) return;
      in[a] = {lo, hi};
    }
    for (int i = in[0].first; i < in[0].second; ++i)
      for (int j = in[1].first; j < in[1].second; ++j) {
        uint8_t* row = occ + index(i, j, 0);
        std::fill(row + in[2].first, row + in[2].second, uint8_t{1});
      }
  }

  /// Any node: its exact inside test at every centre of its range not occupied yet.
  void generic(const CsgNode& n, const std::array<std::pair<int, int>, 3>& r) const {
    for (int i = r[0].first; i < r[0].second; ++i)
      for (int j = r[1].first; j < r[1].second; ++j)
        for (int k = r[2].first; k < r[2].second; ++k) {
          uint8_t& o = occ[index(i, j, k)];
          if (!o) o = n.contains(Eigen::Vector3d(c[0][i], c[1][j], c[2][k])) ? 1 : 0;
        }
  }

  void leavesInto(int i0, int i1) const {
    std::array<std::pair<int, int>, 3> r;
    for (const Leaf& l : leaves) {
      if (stopped()) return;
      if (!clip(l.box, i0, i1, r)) continue;
      switch (l.node->op) {
        case CsgOp::Sphere:
          sphere(*l.node, r);
          break;
        case CsgOp::Box:
          box(*l.node, r);
          break;
        default:
          generic(*l.node, r);
      }
    }
  }

  /// Inflation: signedDistance <= radius on the free centres near a wall or a leaf.
  void inflate(int i0, int i1) const {
    const double reach = robot_radius_m + grid.voxel_size_m;
    std::vector<uint8_t> cand(static_cast<size_t>(i1 - i0) * grid.ny * grid.nz, 0);
    auto mark = [&](const Aabb& b) {
      std::array<std::pair<int, int>, 3> r;
      for (int a = 0; a < 3; ++a) r[a] = rangeOf(c[a], b.min[a], b.max[a]);
      r[0].first = std::max(r[0].first, i0);
      r[0].second = std::min(r[0].second, i1);
      for (int i = r[0].first; i < r[0].second; ++i)
        for (int j = r[1].first; j < r[1].second; ++j) {
          uint8_t* row = cand.data() + (static_cast<size_t>(i - i0) * grid.ny + j) * grid.nz;
          std::fill(row + r[2].first, row + std::max(r[2].first, r[2].second), uint8_t{1});
        }
    };
    for (const Leaf& l : leaves) mark(Aabb{l.box.min.array() - reach, l.box.max.array() + reach});
    // Near the walls: outside the interior box shrunk by the reach, on any axis.
    const Eigen::Vector3d lo = world.bounds.min.array() + world.wall_thickness_m + reach;
    const Eigen::Vector3d hi = world.bounds.max.array() - world.wall_thickness_m - reach;
    const double inf = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d bmin = Eigen::Vector3d::Constant(-inf), bmax = Eigen::Vector3d::Constant(inf);
      bmax[a] = lo[a];
      mark(Aabb{bmin, bmax});
      bmax[a] = inf;
      bmin[a] = hi[a];
      mark(Aabb{bmin, bmax});
    }
    const WorldQueries queries = world.queries();  // checked once, not per voxel
    for (int i = i0; i < i1 && !stopped(); ++i)
      for (int j = 0; j < grid.ny; ++j)
        for (int k = 0; k < grid.nz; ++k) {
          uint8_t& o = occ[index(i, j, k)];
          if (o || !cand[(static_cast<size_t>(i - i0) * grid.ny + j) * grid.nz + k]) continue;
          o = queries.signedDistance(Eigen::Vector3d(c[0][i], c[1][j], c[2][k])) <= robot_radius_m;
        }
  }

  void run(int i0, int i1) const {
    walls(i0, i1);
    if (!degenerate && !stopped()) leavesInto(i0, i1);
    if (robot_radius_m > 0.0 && !stopped()) inflate(i0, i1);
  }
};

/// Runs fn(i0, i1) over contiguous i-slab ranges: results never depend on the thread count.
template <class Fn>
void forSlabs(int nx, int threads, Fn fn) {
  threads = std::max(1, std::min(threads > 0 ? threads : static_cast<int>(hardwareThreads()), nx));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(fn, static_cast<int>(static_cast<int64_t>(nx) * t / threads),
                      static_cast<int>(static_cast<int64_t>(nx) * (t + 1) / threads));
  fn(0, nx / threads);
  for (auto& th : pool) th.join();
}

}  // namespace

void computeOccupancy(const World& world, const GridSpec& grid, double robot_radius_m, int threads,
                      std::vector<uint8_t>& occupied, const std::atomic<bool>* cancel) {
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0.0) {
    std::ostringstream ss;
    ss << "robot_radius_m must be finite and >= 0 (got " << robot_radius_m << ")";
    throw InputError(ss.str());
  }
  occupied.resize(grid.count());
  // A cancel stops each thread's slab within an i-plane of the walls or the inflation, or a leaf
  // (as the EDT stops within a plane); the bits of a run to the end do not depend on it.
  const Raster r(world, grid, robot_radius_m, occupied.data(), cancel);
  forSlabs(grid.nx, threads, [&](int i0, int i1) { r.run(i0, i1); });
}

void computeOccupancyReference(const World& world, const GridSpec& grid, double robot_radius_m,
                               int threads, std::vector<uint8_t>& occupied) {
  occupied.assign(grid.count(), 0);
  const WorldQueries queries = world.queries();  // checked once, not per voxel
  forSlabs(grid.nx, threads, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i)
      for (int j = 0; j < grid.ny; ++j)
        for (int k = 0; k < grid.nz; ++k) {
          const Eigen::Vector3d p = grid.center(i, j, k);
          bool occ = queries.isOccupied(p);
          if (!occ && robot_radius_m > 0.0) occ = queries.signedDistance(p) <= robot_radius_m;
          occupied[grid.index(i, j, k)] = occ ? 1 : 0;
        }
  });
}

}  // namespace rmpbench
