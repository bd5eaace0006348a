// Step model of run 10 (results/gpu/NOTES.md): sphere-tracing step counts of the batch
// benchmark's rays (reference world, 100 obstacles, 256 states with clearance < radius, 1024
// Halton rays) under today's thread→ray assignment (warp waits for its slowest lane) and under
// lane refill with U steps per round (first step hoisted). Not part of the build; numbers only.
// Build against a configured build folder B (here: build-cuda) and run (one command line):
//   g++ -O2 -std=c++17 $(for d in lib/*/include worlds/include; do echo -n "-I$d "; done)
//     -I/usr/include/eigen3 -o /tmp/step_model results/gpu/run10/step_model.cpp
//     $B/lib/map/librmpb_map.a $B/worlds/librmpb_worlds.a $B/lib/policy/librmpb_policy.a
//     $B/lib/collision/librmpb_collision.a $B/lib/core/librmpb_core.a
//   /tmp/step_model OBSTACLES U SEED      (run 10: 100 1 0 and 100 2 0)
#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/halton.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"
using namespace rmpbench;
static int traceSteps(const FieldView& f, const RaycastParams& rp, Vec3f o, Vec3f d, float* hit) {
  const GridRay ray = toGridRay(f, o, d);
  float t = 0.f;
  for (int s = 0; s < rp.max_steps; ++s) {
    float next;
    if (sphereTraceStep(f, rp, ray, t, &next)) {
      *hit = next;
      return s + 1;
    }
    t = next;
  }
  *hit = t;
  return rp.max_steps;
}
int main(int argc, char** argv) {
  const int U = argc > 2 ? atoi(argv[2]) : 1;
  const PolicyParams p = policyPreset("paper");
  for (double voxel : {0.2, 0.05}) {
    GeneratorConfig gc;
    gc.obstacles = argc > 1 ? atoi(argv[1]) : 100;
    gc.seed = argc > 3 ? atoi(argv[3]) : 0;
    World w = generateWorld(gc);
    MapOptions mo;
    mo.voxel_size_m = voxel;
    VoxelMap map = buildMap(w, mo);
    const FieldView f = map.esdfView();
    RaycastParams rp = defaultRaycastParams(p, voxel);
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Aabb in = w.interior();
    std::vector<Vec3f> xs;
    while (xs.size() < 256) {
      Eigen::Vector3d q =
          in.min + (in.max - in.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
      u(rng);
      u(rng);
      u(rng);
      Vec3f x{(float)q.x(), (float)q.y(), (float)q.z()};
      float d = f.nearest(x.x, x.y, x.z);
      if (d <= 0.f || d >= p.radius_m) continue;
      xs.push_back(x);
    }
    const int n = 1024;
    std::vector<Vec3f> dirs(n);
    for (int i = 0; i < n; ++i) dirs[i] = haltonDirection(i);
    double tot = 0, totmax = 0, hits = 0, anyhit_rounds = 0, rounds = 0, refill = 0, refill_blk = 0,
           hitrounds_compact = 0;
    std::vector<int> hist(101, 0);
    for (auto& x : xs) {
      std::vector<int> st(n);
      std::vector<char> h(n);
      for (int i = 0; i < n; ++i) {
        float d;
        st[i] = traceSteps(f, rp, x, dirs[i], &d);
        h[i] = d >= 0 && d < p.radius_m;
        tot += st[i];
        hits += h[i];
        hist[std::min(st[i], 100)]++;
      }
      // today: thread tid of 256 takes rays tid + 256 r; warp = 32 consecutive tids
      for (int wp = 0; wp < 8; ++wp)
        for (int r = 0; r < 4; ++r) {
          int m = 0;
          bool any = false;
          for (int l = 0; l < 32; ++l) {
            int i = 256 * r + 32 * wp + l;
            m = std::max(m, st[i]);
            any |= h[i];
          }
          totmax += m;
          anyhit_rounds += any;
          rounds += 1;
        }
      // lane refill, per-warp pool of 128 rays (warp wp: rays 32wp+256r ... as a list)
      for (int wp = 0; wp < 8; ++wp) {
        std::vector<int> pool;
        for (int r = 0; r < 4; ++r)
          for (int l = 0; l < 32; ++l)
            pool.push_back((st[256 * r + 32 * wp + l] - 1 + U - 1) / U);  // first step hoisted
        size_t next = 32;
        std::vector<int> rem(32);
        for (int l = 0; l < 32; ++l) rem[l] = pool[l];
        int iters = 0;
        while (true) {
          bool act = false;
          for (int l = 0; l < 32; ++l)
            if (rem[l] > 0) act = true;
          if (!act) break;
          ++iters;
          for (int l = 0; l < 32; ++l)
            if (rem[l] > 0) {
              if (--rem[l] == 0 && next < pool.size()) {
                rem[l] = pool[next++];
                while (rem[l] == 0 && next < pool.size()) rem[l] = pool[next++];
              }
            }
          // lanes whose ray needed 0 further steps are refilled at once
        }
        refill += iters;
      }
      // block-wide pool over 1024 rays, 8 warps x 32 lanes, lanes refill from a shared counter
      {
        std::vector<int> rem(256);
        size_t next = 0;
        int iters = 0;
        auto take = [&](int& r) {
          while (next < (size_t)n) {
            r = st[next++] - 1;
            if (r > 0) return;
          }
          r = 0;
        };
        for (auto& r : rem) take(r);
        std::vector<int> warp_iters(8, 0);
        while (true) {  // lockstep approximation: all warps step together
          bool act = false;
          for (int l = 0; l < 256; ++l)
            if (rem[l] > 0) act = true;
          if (!act) break;
          for (int wp = 0; wp < 8; ++wp) {
            bool a = false;
            for (int l = 0; l < 32; ++l) a |= rem[32 * wp + l] > 0;
            warp_iters[wp] += a;
          }
          for (int l = 0; l < 256; ++l)
            if (rem[l] > 0 && --rem[l] == 0) take(rem[l]);
          ++iters;
        }
        for (int v : warp_iters) refill_blk += v;
      }
      // compacted accumulate: rounds of 32 hits per warp
      hitrounds_compact += 0;
    }
    const double rays = 256.0 * n;
    std::printf(
        "voxel %.2f: steps/ray mean %.2f; today warp-max steps per ray-slot %.2f (eff %.0f%%); hit "
        "frac %.3f; warp-rounds with a hit %.3f\n",
        voxel, tot / rays, totmax / rounds, 100 * tot / rays / (totmax / rounds), hits / rays,
        anyhit_rounds / rounds);
    std::printf(
        "  lane refill per warp (first step hoisted): warp iterations per ray-slot %.2f (mean "
        "steps-1 %.2f)\n",
        refill * 32 / rays, tot / rays - 1);
    std::printf("  lane refill per block: %.2f\n", refill_blk * 32 / rays);
    std::printf("  hist:");
    for (int i = 1; i <= 40; ++i) std::printf(" %d:%.3f", i, hist[i] / rays);
    std::printf(" >40:%.3f\n", [&] {
      double s = 0;
      for (int i = 41; i <= 100; ++i) s += hist[i];
      return s / rays;
    }());
  }
}
