#pragma once
/// Small statistics helpers for result summaries.
#include <utility>
#include <vector>

namespace rmpbench {

/// Wilson score interval for k successes of n at 95 % (z = 1.959964); (0, 1) for n = 0.
std::pair<double, double> wilson95(int k, int n);
/// Percentile q ∈ [0, 1] with linear interpolation between order statistics (NumPy's default);
/// NaN for an empty sample. Sorts a copy.
double percentile(std::vector<double> values, double q);

}  // namespace rmpbench
