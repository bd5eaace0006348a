#pragma once
// The power of `rmpbench compare`'s gated success tests (docs/formats.md "rmpbench compare", too
// small to fail): which cells could not show a significant drop at their size.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace rmpbench {

/// The smallest p_worse a cell's success test can give at its size: McNemar's with n paired
/// worlds, all discordant against OUT, 2^-n; Fisher's, BASE all successes and OUT all failures
/// at the cells' trial counts.
double smallestSuccessP(bool paired, long base_trials, long out_trials);

/// A compare cell as warnings name it: "rmp-8 at 25 obstacles", with " (point)" in a sweep.
std::string cellText(const nlohmann::json& cell);

/// For the tested gated success tests of `cells` (compare's cell objects, their success tests
/// marked gated), in a Holm family of `family_size` gated tests at `alpha`: sets each test's
/// "min_p_worse"; null when every cell can reach Holm's smallest threshold alpha / family_size,
/// else {"cells", "of", "min_p_worse", "threshold", "family_size", "alpha", "all"} (docs/
/// formats.md), with one warning line appended to `warnings`.
nlohmann::json successPower(nlohmann::json& cells, double alpha, size_t family_size,
                            nlohmann::json& warnings);

}  // namespace rmpbench
