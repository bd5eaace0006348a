#pragma once
/// Agreement of LiDAR trials run two ways (the CPU planner and the batch arithmetic of
/// rmpbench/sim/lidar_trial.h, on the GPU or emulated on the host). Both run the same source lines;
/// what differs is float rounding: the device's expf/log/cos differ from glibc by an ulp or two and
/// the beam sums run in another order (the CPU planner sums in SIMD lanes), so a step's obstacle
/// sum agrees to ~1e-5 relative whenever an obstacle is within the policy radius (else both are the
/// attractor alone, bit for bit). The loop is damped, so the difference stays small. A trial
/// agrees when its outcome is the same, its step count is within ±2 (the step that first enters
/// the goal's tolerance sphere may flip when the paths differ by a fraction of a millimetre) and
/// its path stays within 1 cm of the CPU's. A trial passing an obstacle at a decision point (left
/// or right of a pillar) may still go its own way: at most k = max(1, N/8) of N trials may
/// disagree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "rmpbench/sim/trial.h"

namespace rmpbench::test {

/// Prints one line per trial and checks the count of disagreeing trials against k.
inline void expectTrialsAgree(const std::vector<std::string>& labels,
                              const std::vector<PlanResult>& cpu,
                              const std::vector<PlanResult>& other, const char* other_name) {
  ASSERT_EQ(cpu.size(), other.size());
  ASSERT_EQ(labels.size(), cpu.size());
  const int n = static_cast<int>(cpu.size());
  const int k = std::max(1, n / 8);
  int disagree = 0;
  for (int i = 0; i < n; ++i) {
    const PlanResult &c = cpu[i], &g = other[i];
    double dev = 0;
    for (size_t s = 0; s < std::min(c.path_m.size(), g.path_m.size()); ++s)
      dev = std::max(dev, (c.path_m[s] - g.path_m[s]).norm());
    const bool agree = c.outcome == g.outcome && std::abs(c.steps - g.steps) <= 2 && dev <= 0.01;
    if (c.steps == g.steps && c.stats.contains("scans") && g.stats.contains("scans")) {
      // The same steps: the same scan schedule and deliveries, exactly.
      EXPECT_EQ(g.stats["scans"], c.stats["scans"]) << labels[i];
      EXPECT_EQ(g.stats["scans_seen"], c.stats["scans_seen"]) << labels[i];
    }
    if (!agree) ++disagree;
    std::printf("  %-30s cpu %-10s %5d steps | %s %-10s %5d steps | max |dx| %.2e m%s\n",
                labels[i].c_str(), outcomeName(c.outcome), c.steps, other_name,
                outcomeName(g.outcome), g.steps, dev, agree ? "" : "  DISAGREE");
  }
  EXPECT_LE(disagree, k) << "of " << n << " trials";
}

}  // namespace rmpbench::test
