#include "voxprm/viz/npy.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "voxprm/core/file_io.h"

namespace voxprm {
namespace {

TEST(Npy, HeaderAndDataBytes) {
  const std::vector<float> data = {1.5f, -2.0f, 0.0f, 3.25f, 4.0f, 5.0f};
  const std::vector<std::size_t> shape = {2, 3};
  const std::string bytes = npyBytes(data, shape);
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
  ASSERT_EQ(dict.size(), 59u);  // 10 + 59 + 1 bytes, padded to 128
  ASSERT_EQ(bytes.size(), 128u + data.size() * 4);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]) + 256 * static_cast<unsigned char>(bytes[9]), 118);
  EXPECT_EQ(bytes.substr(10, dict.size()), dict);
  EXPECT_EQ(bytes[127], '\n');
  EXPECT_EQ(bytes.substr(10 + dict.size(), 127 - 10 - dict.size()),
            std::string(127 - 10 - dict.size(), ' '));
  float back[6];
  std::memcpy(back, bytes.data() + 128, sizeof back);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(back[i], data[i]);
}

TEST(Npy, OneDimensionalShapeHasTrailingComma) {
  const std::vector<std::uint8_t> data = {1, 2, 3};
  const std::vector<std::size_t> shape = {3};
  const std::string bytes = npyBytes(data, shape);
  EXPECT_NE(bytes.find("'descr': '|u1'"), std::string::npos);
  EXPECT_NE(bytes.find("'shape': (3,), }"), std::string::npos);
  EXPECT_EQ(bytes.size() % 64, 3u);
  EXPECT_EQ(bytes.substr(bytes.size() - 3), std::string("\x01\x02\x03", 3));
}

VoxelMap smallMap() {
  VoxelConfig cfg;
  cfg.voxel_size_m = 0.5;
  return buildVoxelMap(makeBox(Vec3(1, 0.6, 0.2), Vec3(2, 1.4, 1.1)),
                       Aabb(Vec3::Zero(), Vec3(3, 2, 1.5)), cfg);
}

TEST(Npy, VoxelArraysAreZyxCOrder) {
  const VoxelMap map = smallMap();
  ASSERT_EQ(map.grid().dims(), Vec3i(6, 4, 3));
  EXPECT_EQ(npyShape(map.grid()), (std::vector<std::size_t>{3, 4, 6}));
  const auto dir = std::filesystem::temp_directory_path() / "voxprm_npy_test";
  std::filesystem::create_directories(dir);
  writeDistanceNpy(dir / "d.npy", map);
  writeOccupancyNpy(dir / "o.npy", map);
  const std::string d = readFile(dir / "d.npy", "npy"), o = readFile(dir / "o.npy", "npy");
  EXPECT_NE(d.find("'shape': (3, 4, 6)"), std::string::npos);
  // Data starts after the 10-byte preamble and the header length stored at bytes 8..9.
  const std::size_t hd =
      10 + static_cast<unsigned char>(d[8]) + 256 * static_cast<unsigned char>(d[9]);
  const std::size_t ho =
      10 + static_cast<unsigned char>(o[8]) + 256 * static_cast<unsigned char>(o[9]);
  EXPECT_EQ(hd % 64, 0u);
  EXPECT_EQ(ho % 64, 0u);
  ASSERT_EQ(d.size(), hd + 4 * map.grid().voxelCount());
  ASSERT_EQ(o.size(), ho + map.grid().voxelCount());
  for (std::size_t v = 0; v < map.grid().voxelCount(); ++v) {
    float x;
    std::memcpy(&x, d.data() + hd + 4 * v, 4);
    ASSERT_EQ(x, map.distance()[v]);
    ASSERT_EQ(o[ho + v], map.occupied(v) ? 1 : 0);
  }
  std::filesystem::remove_all(dir);
}

// Loads the files with NumPy when python3 with numpy is installed.
TEST(Npy, NumpyLoadsTheFiles) {
  std::string python;
  for (const char* candidate : {"/usr/bin/python3", "python3"}) {
    const std::string probe = std::string(candidate) + " -c 'import numpy' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) GTEST_SKIP() << "python3 with numpy is not available";
  const VoxelMap map = smallMap();
  const auto dir = std::filesystem::temp_directory_path() / "voxprm_npy_numpy_test";
  std::filesystem::create_directories(dir);
  writeDistanceNpy(dir / "d.npy", map);
  writeOccupancyNpy(dir / "o.npy", map);
  // Voxel (i, j, k) = (5, 2, 1) is arr[1, 2, 5].
  const std::size_t id = map.grid().linear(Vec3i(5, 2, 1));
  ASSERT_GT(map.distance()[id], 0.0f);
  std::ostringstream hex;
  hex << std::hexfloat << static_cast<double>(map.distance()[id]);
  std::ostringstream script;
  script << "import numpy as np; d = np.load('" << (dir / "d.npy").string() << "'); o = np.load('"
         << (dir / "o.npy").string() << "'); "
         << "print(d.shape, d.dtype, o.shape, o.dtype, d[1, 2, 5].item() == float.fromhex('"
         << hex.str() << "'), int(o.sum()))";
  const std::string cmd = python + " -c \"" + script.str() + "\"";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[512] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, pipe);
  ASSERT_EQ(pclose(pipe), 0);
  std::ostringstream expect;
  expect << "(3, 4, 6) float32 (3, 4, 6) uint8 True " << map.stats().occupied_voxels << "\n";
  EXPECT_EQ(std::string(buf, n), expect.str());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace voxprm
