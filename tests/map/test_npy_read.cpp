// The .npy reader (docs/formats.md, .npy grids): what writeNpy writes reads back byte for byte,
// NumPy's own header versions are accepted, and each kind of bad file is an InputError naming
// the file and the part of it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {
namespace {

std::string npyFile(const std::string& dict, size_t data_bytes, int major = 1) {
  std::string out("\x93NUMPY", 6);
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  const size_t len = dict.size();
  for (int b = 0; b < (major == 1 ? 2 : 4); ++b) out.push_back(static_cast<char>(len >> (8 * b)));
  return out + dict + std::string(data_bytes, '\x01');
}

std::string message(const std::string& bytes) {
  try {
    (void)parseNpy(bytes, "g.npy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(NpyRead, RoundTripOfWhatWriteNpyWrites) {
  GridSpec g;
  g.nx = 2;
  g.ny = 3;
  g.nz = 4;
  std::vector<float> v(g.count());
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.5f * static_cast<float>(i) - 3.0f;
  const std::string path =
      ::testing::TempDir() + "rmpb_read_" + std::to_string(::getpid()) + ".npy";
  writeNpy(path, g, v);
  const NpyArray a = readNpy(path);
  EXPECT_EQ(a.descr, "<f4");
  EXPECT_EQ(a.shape, (std::vector<size_t>{2, 3, 4}));
  ASSERT_EQ(a.data.size(), v.size() * 4);
  EXPECT_EQ(std::memcmp(a.data.data(), v.data(), a.data.size()), 0);
  std::remove(path.c_str());
}

TEST(NpyRead, NumpyHeaderVersionsAndSpellings) {
  const std::string dict = "{'descr': '|u1', 'fortran_order': False, 'shape': (3,), }\n";
  for (int major : {1, 2, 3}) {
    const NpyArray a = parseNpy(npyFile(dict, 3, major), "g.npy");
    EXPECT_EQ(a.shape, (std::vector<size_t>{3}));
  }
  EXPECT_EQ(
      parseNpy(npyFile("{\"shape\": (), \"fortran_order\": False, \"descr\": \"<f4\"}", 4), "g.npy")
          .shape.size(),
      0u);  // a scalar: shape (), one item
}

TEST(NpyRead, EachBadPartIsNamed) {
  const std::string ok = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2), }";
  EXPECT_EQ(message(npyFile(ok, 16)), "accepted");
  EXPECT_EQ(message("not numpy"), "g.npy: .npy magic: not a NumPy .npy file");
  EXPECT_NE(message(npyFile(ok, 16, 4)).find("g.npy: .npy version: 4.0"), std::string::npos);
  EXPECT_NE(message(npyFile(ok, 15)).find("data: 15 bytes, the shape needs 16"), std::string::npos);
  EXPECT_NE(message(npyFile("{'descr': '<f8', 'fortran_order': False, 'shape': (2,)}", 16))
                .find("descr: '<f8' is not supported"),
            std::string::npos);
  EXPECT_NE(message(npyFile("{'descr': '<f4', 'fortran_order': True, 'shape': (2,)}", 8))
                .find("fortran_order"),
            std::string::npos);
  EXPECT_NE(message(npyFile("{'descr': '<f4', 'descr': '<f4', 'fortran_order': False, "
                            "'shape': (2,)}",
                            8))
                .find("repeated key 'descr'"),
            std::string::npos);
  EXPECT_NE(message(npyFile("{'descr': '<f4', 'fortran_order': False, 'shape': "
                            "(99999999999999999999,)}",
                            0))
                .find("too large"),
            std::string::npos);
  EXPECT_NE(message(npyFile("{'descr': '<f4', 'fortran_order': False, 'shape': "
                            "(4294967296, 4294967296, 4294967296)}",
                            0))
                .find("shape: too large"),
            std::string::npos);
  std::string cut = npyFile(ok, 16);
  cut[8] = '\xff';  // header length beyond the file
  EXPECT_NE(message(cut).find("header: length beyond the end"), std::string::npos);
}

TEST(NpyRead, NotARegularFile) {
  EXPECT_THROW(readNpy("/dev/zero"), InputError);
  EXPECT_THROW(readNpy("/nonexistent/x.npy"), InputError);
}

}  // namespace
}  // namespace rmpbench
