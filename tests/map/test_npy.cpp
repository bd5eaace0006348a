// .npy output: header bytes as the NumPy v1.0 format defines them, and a byte-exact round trip.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {
namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string tempPath(const char* name) {
  return ::testing::TempDir() + "rmpb_" + std::to_string(::getpid()) + "_" + name;
}

/// Minimal .npy reader for the test: returns the header dict and the data bytes.
void parseNpy(const std::string& bytes, std::string& dict, std::string& data) {
  ASSERT_GE(bytes.size(), 10u);
  ASSERT_EQ(bytes.substr(0, 6), std::string("\x93NUMPY"));
  ASSERT_EQ(bytes[6], '\x01');
  ASSERT_EQ(bytes[7], '\x00');
  const size_t len = static_cast<unsigned char>(bytes[8]) |
                     (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  ASSERT_EQ((10 + len) % 64, 0u);  // data aligned to 64 bytes
  ASSERT_LE(10 + len, bytes.size());
  dict = bytes.substr(10, len);
  data = bytes.substr(10 + len);
}

GridSpec smallGrid() {
  GridSpec g;
  g.nx = 2;
  g.ny = 3;
  g.nz = 4;
  return g;
}

TEST(Npy, FloatHeaderAndRoundTrip) {
  const GridSpec g = smallGrid();
  std::vector<float> v(g.count());
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.5f * static_cast<float>(i) - 3.25f;
  const std::string path = tempPath("f.npy");
  writeNpy(path, g, v);
  std::string dict, data;
  parseNpy(readAll(path), dict, data);
  EXPECT_EQ(dict.back(), '\n');
  EXPECT_EQ(dict.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 4), }", 0), 0u)
      << dict;
  // Only spaces between the dict's closing brace and the newline.
  EXPECT_EQ(dict.find_first_not_of(' ', dict.find('}') + 1), dict.size() - 1);
  ASSERT_EQ(data.size(), v.size() * 4);
  std::vector<float> back(v.size());
  std::memcpy(back.data(), data.data(), data.size());
  EXPECT_EQ(back, v);
  ::unlink(path.c_str());
}

TEST(Npy, ByteHeaderAndRoundTrip) {
  const GridSpec g = smallGrid();
  std::vector<uint8_t> v(g.count());
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<uint8_t>(i % 2);
  const std::string path = tempPath("u.npy");
  writeNpy(path, g, v);
  std::string dict, data;
  parseNpy(readAll(path), dict, data);
  EXPECT_EQ(dict.rfind("{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3, 4), }", 0), 0u)
      << dict;
  EXPECT_EQ(std::vector<uint8_t>(data.begin(), data.end()), v);
  ::unlink(path.c_str());
}

TEST(Npy, SizeMismatchIsAnInputError) {
  EXPECT_THROW(writeNpy(tempPath("bad.npy"), smallGrid(), std::vector<float>(5)), InputError);
}

}  // namespace
}  // namespace rmpbench
