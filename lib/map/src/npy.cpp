// NumPy .npy v1.0 writer and a strict reader
// (https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html).
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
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
    throw InputError(path + ": " + counted(values.size(), "value") + " for a grid of " +
                     counted(grid.count(), "voxel"));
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

namespace {

/// The header dict, e.g. {'descr': '<f4', 'fortran_order': False, 'shape': (3, 4, 5), }: a
/// Python literal with exactly these three keys, read by a small scanner.
class DictScanner {
 public:
  DictScanner(const std::string& text, const std::string& source) : t_(text), src_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(src_ + ": .npy header: " + what);
  }
  void space() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\t')) ++i_;
  }
  bool take(char c) {
    space();
    if (i_ < t_.size() && t_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "' at offset " + std::to_string(i_));
  }
  std::string quoted() {
    space();
    if (i_ >= t_.size() || (t_[i_] != '\'' && t_[i_] != '"')) fail("expected a quoted string");
    const char q = t_[i_++];
    const size_t end = t_.find(q, i_);
    if (end == std::string::npos) fail("unterminated string");
    std::string s = t_.substr(i_, end - i_);
    i_ = end + 1;
    return s;
  }
  bool boolean() {
    space();
    for (const auto& [word, value] : {std::pair<const char*, bool>{"False", false}, {"True", true}})
      if (t_.compare(i_, std::strlen(word), word) == 0) {
        i_ += std::strlen(word);
        return value;
      }
    fail("expected True or False");
  }
  size_t dimension() {
    space();
    size_t v = 0, digits = 0;
    while (i_ < t_.size() && t_[i_] >= '0' && t_[i_] <= '9') {
      const size_t d = static_cast<size_t>(t_[i_++] - '0');
      if (v > (std::numeric_limits<size_t>::max() - d) / 10) fail("shape dimension too large");
      v = v * 10 + d;
      ++digits;
    }
    if (digits == 0) fail("expected a shape dimension");
    (void)take('L');  // Python 2 longs
    return v;
  }
  std::vector<size_t> tuple() {
    expect('(');
    std::vector<size_t> dims;
    while (!take(')')) {
      if (dims.size() >= 32) fail("more than 32 dimensions");
      dims.push_back(dimension());
      if (!take(',')) {
        expect(')');
        break;
      }
    }
    return dims;
  }
  bool atEnd() {
    space();
    return i_ == t_.size();
  }

 private:
  const std::string& t_;
  const std::string& src_;
  size_t i_ = 0;
};

[[noreturn]] void npyFail(const std::string& source, const std::string& what) {
  throw InputError(source + ": .npy " + what);
}

uint32_t littleEndian(const std::string& b, size_t at, int bytes) {
  uint32_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + k]);
  return v;
}

}  // namespace

NpyArray parseNpy(const std::string& bytes, const std::string& source) {
  const auto fail = [&source](const std::string& what) { npyFail(source, what); };
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY", 6) != 0)
    fail("magic: not a NumPy .npy file");
  const int major = static_cast<unsigned char>(bytes[6]);
  if (major < 1 || major > 3)
    fail("version: " + std::to_string(major) + "." +
         std::to_string(static_cast<unsigned char>(bytes[7])) + " (this build reads 1.0 to 3.0)");
  const size_t len_bytes = major == 1 ? 2 : 4, start = 8 + len_bytes;
  if (bytes.size() < start) fail("header: truncated");
  const size_t header_len = littleEndian(bytes, 8, static_cast<int>(len_bytes));
  if (header_len > bytes.size() - start) fail("header: length beyond the end of the file");
  const std::string header = bytes.substr(start, header_len);
  DictScanner d(header, source);
  NpyArray out;
  bool have_descr = false, have_order = false, have_shape = false;
  d.expect('{');
  while (!d.take('}')) {
    const std::string key = d.quoted();
    d.expect(':');
    if (key == "descr" && !have_descr) {
      out.descr = d.quoted();
      have_descr = true;
    } else if (key == "fortran_order" && !have_order) {
      if (d.boolean()) d.fail("fortran_order: True is not supported (C order only)");
      have_order = true;
    } else if (key == "shape" && !have_shape) {
      out.shape = d.tuple();
      have_shape = true;
    } else {
      d.fail("unexpected or repeated key '" + key + "'");
    }
    if (!d.take(',')) {
      d.expect('}');
      break;
    }
  }
  if (!d.atEnd()) d.fail("text after the dict");
  if (!have_descr || !have_order || !have_shape)
    d.fail("needs the keys 'descr', 'fortran_order' and 'shape'");
  size_t item = 0;
  if (out.descr == "<f4") {
    item = 4;
  } else if (out.descr == "|u1" || out.descr == "<u1") {
    item = 1;
  } else {
    d.fail("descr: '" + out.descr + "' is not supported ('<f4' or '|u1')");
  }
  size_t count = item;
  for (size_t n : out.shape) {
    if (n != 0 && count > std::numeric_limits<size_t>::max() / n) fail("shape: too large");
    count *= n;
  }
  const size_t have = bytes.size() - start - header_len;
  if (have != count)
    fail("data: " + counted(have, "byte") + ", the shape needs " + std::to_string(count));
  out.data = bytes.substr(start + header_len);
  return out;
}

NpyArray readNpy(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": cannot open file (not a regular file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseNpy(ss.str(), path);
}

}  // namespace rmpbench
