// Colour legend: a translucent box with a swatch and a text label per entry.
#include "rmpbench/render/legend.h"

#include <algorithm>
#include <cmath>

namespace rmpbench {

namespace {

#include "font_data.inc"

void blend(Image& img, int x, int y, float r, float g, float b, float a) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || a <= 0.f) return;
  uint8_t* p = &img.rgba[(static_cast<size_t>(y) * img.width + x) * 4];
  const float c[3] = {r, g, b};
  for (int k = 0; k < 3; ++k)
    p[k] = static_cast<uint8_t>(std::lround((1.f - a) * p[k] + a * 255.f * c[k]));
  p[3] = 255;
}

}  // namespace

void fillRect(Image& img, int x0, int y0, int w, int h, const Eigen::Vector3f& c, float a) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) blend(img, x, y, c.x(), c.y(), c.z(), a);
}

int textWidth(const std::string& s, int scale) {
  return static_cast<int>(s.size()) * kGlyphW * scale;
}
int textHeight(int scale) { return kGlyphH * scale; }
int legendScale(int width) { return std::max(1, (width + 799) / 800); }

void drawText(Image& img, int x0, int y0, const std::string& s, int scale,
              const Eigen::Vector3f& color) {
  for (size_t i = 0; i < s.size(); ++i) {
    int ch = static_cast<unsigned char>(s[i]);
    if (ch < 32 || ch > 126) ch = '?';
    const unsigned char* g = kGlyphs[ch - 32];
    for (int gy = 0; gy < kGlyphH; ++gy)
      for (int gx = 0; gx < kGlyphW; ++gx) {
        const float a = g[gy * kGlyphW + gx] / 255.f;
        if (a <= 0.f) continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx)
            blend(img, x0 + static_cast<int>(i) * kGlyphW * scale + gx * scale + sx,
                  y0 + gy * scale + sy, color.x(), color.y(), color.z(), a);
      }
  }
}

void drawLegend(Image& img, const std::vector<LegendEntry>& entries) {
  if (entries.empty() || img.width < 4 * kGlyphW || img.height < 4 * kGlyphH) return;
  const int scale = legendScale(img.width);
  const int line = (kGlyphH + 4) * scale, pad = 6 * scale, swatch = 3 * kGlyphW * scale / 2;
  const int max_lines = std::max(1, (img.height - 2 * pad) / line);
  std::vector<LegendEntry> shown = entries;
  if (static_cast<int>(shown.size()) > max_lines) {
    const size_t more = shown.size() - (max_lines - 1);
    shown.resize(max_lines - 1);
    shown.push_back({"+" + std::to_string(more) + " more", Eigen::Vector3f(1, 1, 1)});
  }
  size_t chars = 0;
  for (const LegendEntry& e : shown) chars = std::max(chars, e.label.size());
  const int max_chars = std::max(4, (img.width - 3 * pad - swatch) / (kGlyphW * scale) - 1);
  const int w =
      pad * 3 + swatch + static_cast<int>(std::min<size_t>(chars, max_chars)) * kGlyphW * scale;
  const int h = pad * 2 + static_cast<int>(shown.size()) * line;
  fillRect(img, pad, pad, w, h, Eigen::Vector3f(1, 1, 1), 0.82f);
  for (size_t i = 0; i < shown.size(); ++i) {
    const int y = 2 * pad + static_cast<int>(i) * line;
    const int sh = kGlyphH * scale * 2 / 3;
    fillRect(img, 2 * pad, y + (kGlyphH * scale - sh) / 2, swatch, sh, Eigen::Vector3f(0, 0, 0),
             1.f);
    fillRect(img, 2 * pad + scale, y + (kGlyphH * scale - sh) / 2 + scale, swatch - 2 * scale,
             sh - 2 * scale, shown[i].color, 1.f);
    std::string label = shown[i].label;
    if (static_cast<int>(label.size()) > max_chars) label = label.substr(0, max_chars - 1) + "~";
    drawText(img, 3 * pad + swatch, y, label, scale);
  }
}

}  // namespace rmpbench
