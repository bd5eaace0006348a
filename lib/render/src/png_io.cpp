// PNG encoding to memory with libpng (errors via longjmp are turned into exceptions here).
#include <png.h>

#include <csetjmp>
#include <memory>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/render/image.h"

namespace rmpbench {

namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void noFlush(png_structp) {}

/// Owns the libpng write structures.
struct PngWriter {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngWriter() {
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (png) info = png_create_info_struct(png);
  }
  ~PngWriter() { png_destroy_write_struct(&png, info ? &info : nullptr); }
  PngWriter(const PngWriter&) = delete;  // NOTE: owns libpng handles.
  PngWriter& operator=(const PngWriter&) = delete;
};

}  // namespace

std::string encodePng(const Image& image, int compression_level) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw InputError("encodePng: image is empty or its buffer does not match " +
                     std::to_string(image.width) + "x" + std::to_string(image.height));
  if (compression_level < 0 || compression_level > 9)
    throw InputError("encodePng: compression level must be in [0, 9]");
  bool opaque = true;
  for (size_t i = 3; i < image.rgba.size() && opaque; i += 4) opaque = image.rgba[i] == 255;
  const int channels = opaque ? 3 : 4;
  std::vector<uint8_t> rows(static_cast<size_t>(image.width) * image.height * channels);
  for (size_t p = 0, n = static_cast<size_t>(image.width) * image.height; p < n; ++p)
    for (int c = 0; c < channels; ++c) rows[p * channels + c] = image.rgba[p * 4 + c];
  std::vector<png_bytep> row_ptrs(image.height);
  for (int y = 0; y < image.height; ++y)
    row_ptrs[y] = rows.data() + static_cast<size_t>(y) * image.width * channels;

  std::string out;
  PngWriter w;
  if (!w.png || !w.info) throw ResourceError("encodePng: libpng could not allocate its state");
  // NOTE: libpng reports errors by longjmp; nothing with a destructor is created between here
  // and the end of the encoding, so jumping back is safe.
  if (setjmp(png_jmpbuf(w.png))) throw ResourceError("encodePng: libpng failed to encode");
  png_set_write_fn(w.png, &out, appendBytes, noFlush);
  png_set_compression_level(w.png, compression_level);
  png_set_IHDR(w.png, w.info, image.width, image.height, 8,
               opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_rows(w.png, w.info, row_ptrs.data());
  png_write_png(w.png, w.info, PNG_TRANSFORM_IDENTITY, nullptr);
  return out;
}

void writePng(const std::string& path, const Image& image) {
  writeFileAtomic(path, encodePng(image));
}

}  // namespace rmpbench
