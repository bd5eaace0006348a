// Exactness of the signed EDT against a brute-force nearest-site search. The integer transform
// must match the brute force exactly (no tolerance: both are exact integer squared distances);
// the metre field must equal sqrt(d²)·voxel to float rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {
namespace {

struct Dims {
  int nx, ny, nz;
};

/// O(N²) reference: signed squared distance to the nearest voxel centre of the other class.
std::vector<int32_t> bruteForce(const Dims& d, const std::vector<uint8_t>& occ) {
  std::vector<int32_t> out(occ.size());
  for (int i = 0; i < d.nx; ++i)
    for (int j = 0; j < d.ny; ++j)
      for (int k = 0; k < d.nz; ++k) {
        const size_t a = (static_cast<size_t>(i) * d.ny + j) * d.nz + k;
        int64_t best = -1;
        for (int i2 = 0; i2 < d.nx; ++i2)
          for (int j2 = 0; j2 < d.ny; ++j2)
            for (int k2 = 0; k2 < d.nz; ++k2) {
              const size_t b = (static_cast<size_t>(i2) * d.ny + j2) * d.nz + k2;
              if (occ[b] == occ[a]) continue;
              const int64_t s = int64_t(i - i2) * (i - i2) + int64_t(j - j2) * (j - j2) +
                                int64_t(k - k2) * (k - k2);
              if (best < 0 || s < best) best = s;
            }
        const int32_t m = best < 0 ? kEdtNoSite : static_cast<int32_t>(best);
        out[a] = occ[a] ? -m : m;
      }
  return out;
}

std::vector<uint8_t> randomOccupancy(const Dims& d, double p, uint32_t seed) {
  std::mt19937 rng(seed);  // only the test data: the transform itself is deterministic
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<uint8_t> occ(static_cast<size_t>(d.nx) * d.ny * d.nz);
  for (auto& o : occ) o = u(rng) < p ? 1 : 0;
  return occ;
}

void expectMatchesBruteForce(const Dims& d, const std::vector<uint8_t>& occ, int threads) {
  std::vector<int32_t> sq;
  signedEdtSquaredVox(d.nx, d.ny, d.nz, occ, threads, sq);
  const std::vector<int32_t> ref = bruteForce(d, occ);
  ASSERT_EQ(sq.size(), ref.size());
  size_t bad = 0;
  for (size_t v = 0; v < sq.size(); ++v) {
    if (sq[v] != ref[v] && bad++ < 5) {
      ADD_FAILURE() << "grid " << d.nx << "x" << d.ny << "x" << d.nz << " voxel " << v << ": edt "
                    << sq[v] << " brute force " << ref[v];
    }
  }
  EXPECT_EQ(bad, 0u);
}

const std::vector<Dims>& shapes() {
  // Cubic, non-cubic, 1-voxel-thick, and sizes around the 16-column tile width.
  static const std::vector<Dims> s = {{1, 1, 1},  {1, 1, 9},   {9, 1, 1},  {1, 9, 1},   {1, 6, 7},
                                      {6, 1, 7},  {6, 7, 1},   {5, 5, 5},  {4, 7, 13},  {13, 3, 6},
                                      {8, 17, 2}, {16, 5, 17}, {3, 2, 33}, {11, 12, 15}};
  return s;
}

TEST(SignedEdt, MatchesBruteForceOnRandomGrids) {
  uint32_t seed = 1;
  for (const Dims& d : shapes())
    for (double p : {0.02, 0.2, 0.5, 0.8, 0.98})
      expectMatchesBruteForce(d, randomOccupancy(d, p, seed++), 2);
}

TEST(SignedEdt, MatchesBruteForceSingleThreaded) {
  uint32_t seed = 100;
  for (const Dims& d : shapes()) expectMatchesBruteForce(d, randomOccupancy(d, 0.3, seed++), 1);
}

/// Columns longer than the scan limit (24 rows): open runs whose nearest site is farther than that
/// force the envelope fallback (a grid with one site at one end of a 60-row column needs d = 59).
std::vector<std::pair<Dims, std::vector<uint8_t>>> longGrids() {
  std::vector<std::pair<Dims, std::vector<uint8_t>>> g;
  uint32_t seed = 500;
  for (const Dims& d : {Dims{3, 60, 9}, Dims{60, 2, 11}, Dims{2, 3, 70}, Dims{30, 30, 3}})
    for (double p : {0.01, 0.1, 0.5, 0.99}) g.emplace_back(d, randomOccupancy(d, p, seed++));
  for (const Dims& d : {Dims{60, 3, 9}, Dims{9, 60, 3}, Dims{3, 9, 60}}) {
    std::vector<uint8_t> one_site(static_cast<size_t>(d.nx) * d.ny * d.nz, 0), one_hole;
    one_site[0] = 1;
    one_hole.assign(one_site.size(), 1);
    one_hole[0] = 0;
    g.emplace_back(d, one_site);
    g.emplace_back(d, one_hole);
  }
  return g;
}

TEST(SignedEdt, MatchesBruteForceOnColumnsLongerThanTheScan) {
  for (const auto& [d, occ] : longGrids()) expectMatchesBruteForce(d, occ, 2);
}

TEST(SignedEdt, PortableScanMatchesBruteForce) {
  // The AVX2 scan is the default where the CPU has it; the portable one must give the same.
  detail::setEdtPortableScan(true);
  uint32_t seed = 900;
  for (const Dims& d : shapes())
    for (double p : {0.05, 0.5, 0.95}) expectMatchesBruteForce(d, randomOccupancy(d, p, seed++), 1);
  for (const auto& [d, occ] : longGrids()) expectMatchesBruteForce(d, occ, 1);
  detail::setEdtPortableScan(false);
}

TEST(SignedEdt, SingleOccupiedSiteGivesExactDistances) {
  const Dims d{7, 5, 9};
  std::vector<uint8_t> occ(7 * 5 * 9, 0);
  occ[(2 * 5 + 3) * 9 + 4] = 1;  // site at (2, 3, 4)
  std::vector<int32_t> sq;
  signedEdtSquaredVox(d.nx, d.ny, d.nz, occ, 2, sq);
  for (int i = 0; i < d.nx; ++i)
    for (int j = 0; j < d.ny; ++j)
      for (int k = 0; k < d.nz; ++k) {
        const bool site = i == 2 && j == 3 && k == 4;
        // The site's nearest free voxel is a face neighbour (d² = 1, negative: occupied).
        const int32_t expect =
            site ? -1 : (i - 2) * (i - 2) + (j - 3) * (j - 3) + (k - 4) * (k - 4);
        EXPECT_EQ(sq[(i * 5 + j) * 9 + k], expect) << i << "," << j << "," << k;
      }
  expectMatchesBruteForce(d, occ, 1);
}

TEST(SignedEdt, AllFreeIsPlusDiagonalAllOccupiedIsMinusDiagonal) {
  GridSpec g;
  g.nx = 4;
  g.ny = 3;
  g.nz = 5;
  g.voxel_size_m = 0.5;
  const float diag = static_cast<float>(std::sqrt(16.0 + 9.0 + 25.0) * 0.5);
  std::vector<float> esdf;
  signedEdt(g, std::vector<uint8_t>(g.count(), 0), 2, esdf);
  for (float v : esdf) EXPECT_EQ(v, diag);
  signedEdt(g, std::vector<uint8_t>(g.count(), 1), 2, esdf);
  for (float v : esdf) EXPECT_EQ(v, -diag);
  std::vector<int32_t> sq;
  signedEdtSquaredVox(g.nx, g.ny, g.nz, std::vector<uint8_t>(g.count(), 1), 1, sq);
  for (int32_t v : sq) EXPECT_EQ(v, -kEdtNoSite);
}

TEST(SignedEdt, SignConventionAndMetres) {
  // A slab of occupied voxels at i = 0..2 in a 10x1x1 grid at 0.1 m.
  GridSpec g;
  g.nx = 10;
  g.ny = 1;
  g.nz = 1;
  g.voxel_size_m = 0.1;
  std::vector<uint8_t> occ(10, 0);
  occ[0] = occ[1] = occ[2] = 1;
  std::vector<float> esdf;
  signedEdt(g, occ, 1, esdf);
  // Tolerance: one float rounding of sqrt(d²)·voxel (relative 1e-6 is generous).
  const double expect[10] = {-0.3, -0.2, -0.1, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(esdf[i], expect[i], 1e-6) << i;
}

TEST(SignedEdt, MetresAreSqrtOfSquaredVoxels) {
  const Dims d{9, 11, 13};
  const auto occ = randomOccupancy(d, 0.3, 7);
  GridSpec g;
  g.nx = d.nx;
  g.ny = d.ny;
  g.nz = d.nz;
  g.voxel_size_m = 0.05;
  std::vector<float> esdf;
  std::vector<int32_t> sq;
  signedEdt(g, occ, 2, esdf);
  signedEdtSquaredVox(d.nx, d.ny, d.nz, occ, 2, sq);
  for (size_t v = 0; v < sq.size(); ++v) {
    const double m = std::sqrt(std::abs(static_cast<double>(sq[v]))) * 0.05;
    EXPECT_EQ(esdf[v], static_cast<float>(sq[v] < 0 ? -m : m));  // exact: same formula
    EXPECT_EQ(esdf[v] < 0, occ[v] == 1);                         // sign = occupancy
  }
}

TEST(SignedEdt, ThreadCountDoesNotChangeResultBitwise) {
  const Dims d{37, 29, 41};
  const auto occ = randomOccupancy(d, 0.4, 11);
  GridSpec g;
  g.nx = d.nx;
  g.ny = d.ny;
  g.nz = d.nz;
  g.voxel_size_m = 0.1;
  std::vector<float> a, b, c;
  signedEdt(g, occ, 1, a);
  signedEdt(g, occ, 2, b);
  signedEdt(g, occ, 5, c);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)), 0);
}

TEST(SignedEdt, RejectsAxisTooLong) {
  std::vector<int32_t> sq;
  try {
    signedEdtSquaredVox(40000, 1, 1, std::vector<uint8_t>(40000, 0), 1, sq);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("voxel_size"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rmpbench
