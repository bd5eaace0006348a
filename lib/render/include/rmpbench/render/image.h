#pragma once
/// 8-bit RGBA images and their PNG encoding (libpng, in memory; files written atomically).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rmpbench {

/// An RGBA8 image; row 0 is the top row.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  ///< width·height·4 bytes, row-major from the top

  /// Pixel (x, y), y = 0 at the top.
  std::array<uint8_t, 4> pixel(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
};

/// PNG bytes of `image`: 8-bit RGB when every alpha is 255, else RGBA; zlib level 0..9.
/// InputError for an empty or inconsistent image.
std::string encodePng(const Image& image, int compression_level = 9);
/// Encodes and writes `path` atomically (temp file + rename); InputError naming it on failure.
void writePng(const std::string& path, const Image& image);

}  // namespace rmpbench
