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

/// Drawing helpers for overlays (the scan figure's colour bar): text in the legend's bitmap font
/// with its top-left corner at (x, y), glyphs `scale`× their 10 × 18 px; a filled rectangle
/// blended with opacity `alpha`. Pixels outside the image are skipped.
void drawText(Image& image, int x, int y, const std::string& text, int scale,
              const Eigen::Vector3f& color = Eigen::Vector3f(0, 0, 0));
void fillRect(Image& image, int x, int y, int w, int h, const Eigen::Vector3f& color,
              float alpha = 1.f);
/// Width and height in pixels of `text` drawn at `scale`.
int textWidth(const std::string& text, int scale);
int textHeight(int scale);
/// The glyph scale drawLegend uses for an image `width` pixels wide (1 up to 800 px, 2 up to 1600).
int legendScale(int width);

}  // namespace rmpbench
