#pragma once
/// A colour legend drawn into a rendered image (docs/method.md §8.5): one swatch and label per
/// entry in a box in a corner, with a built-in bitmap font (ASCII; other bytes draw as '?').
#include <Eigen/Core>
#include <string>
#include <vector>

#include "rmpbench/render/image.h"

namespace rmpbench {

struct LegendEntry {
  std::string label;
  Eigen::Vector3f color;  ///< RGB in [0, 1]
};

/// Draws the legend in the top-left corner; glyphs scale with the image (1× up to 800 px wide,
/// 2× up to 1600, ...). Entries that do not fit the height are summarized as "+N more".
void drawLegend(Image& image, const std::vector<LegendEntry>& entries);

}  // namespace rmpbench
