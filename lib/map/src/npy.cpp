// NumPy .npy v1.0 writer (https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html).
#include <cstring>
#include <string>
#include <vector>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {
namespace {

static_assert(sizeof(float) == 4, "'<f4' needs 32-bit floats");

bool hostIsLittleEndian() {
  const uint32_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

/// Magic, version 1.0, header length and the dict padded with spaces so that the data starts on
/// a 64-byte boundary; the header ends with '\n'.
std::string npyHeader(const char* descr, const GridSpec& grid) {
  std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                     std::to_string(grid.nx) + ", " + std::to_string(grid.ny) + ", " +
                     std::to_string(grid.nz) + "), }";
  const size_t preamble = 10;  // magic (6) + version (2) + header length (2)
  size_t total = preamble + dict.size() + 1;
  total = (total + 63) / 64 * 64;
  dict.append(total - preamble - dict.size() - 1, ' ');
  dict.push_back('\n');
  const size_t len = dict.size();
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(len & 0xff));
  out.push_back(static_cast<char>((len >> 8) & 0xff));
  return out + dict;
}

template <class T>
void writeNpyImpl(const std::string& path, const GridSpec& grid, const std::vector<T>& values,
                  const char* descr) {
  if (values.size() != grid.count()) {
    throw InputError(path + ": " + std::to_string(values.size()) + " values for a grid of " +
                     std::to_string(grid.count()) + " voxels");
  }
  if (sizeof(T) > 1 && !hostIsLittleEndian()) throw InputError(path + ": big-endian host");
  std::string content = npyHeader(descr, grid);
  const size_t header = content.size();
  content.resize(header + values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(&content[header], values.data(), values.size() * sizeof(T));
  writeFileAtomic(path, content);
}

}  // namespace

void writeNpy(const std::string& path, const GridSpec& grid, const std::vector<float>& values) {
  writeNpyImpl(path, grid, values, "<f4");
}

void writeNpy(const std::string& path, const GridSpec& grid, const std::vector<uint8_t>& values) {
  writeNpyImpl(path, grid, values, "|u1");
}

}  // namespace rmpbench
