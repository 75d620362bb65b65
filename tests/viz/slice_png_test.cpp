#include "voxprm/viz/slice_png.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/viz/canvas.h"

namespace voxprm {
namespace {

// A 21 x 9 x 9 room with the border as obstacle and a wall at i = 6; the bigger room's
// centre line (j = k = 4, i = 10..16) is medial.
VoxelMap room() {
  VoxelConfig cfg;
  cfg.voxel_size_m = 1.0;
  cfg.border_as_obstacle = true;
  cfg.relaxation = 2;
  return buildVoxelMap(makeBox(Vec3(6.2, 0, 0), Vec3(6.8, 9, 9)),
                       Aabb(Vec3::Zero(), Vec3(21, 9, 9)), cfg);
}

TEST(HeatColour, EndsAndMonotoneRed) {
  EXPECT_EQ(heatColour(0.0), (Rgb{30, 20, 90}));
  EXPECT_EQ(heatColour(1.0), (Rgb{210, 30, 20}));
  EXPECT_EQ(heatColour(-3.0), heatColour(0.0));
  EXPECT_EQ(heatColour(7.0), heatColour(1.0));
}

TEST(SliceImage, VoxelsAreColouredByKind) {
  const VoxelMap map = room();
  const GridGeometry& g = map.grid();
  const double max_c = map.stats().max_clearance_m;
  for (SliceAxis axis : {SliceAxis::x, SliceAxis::y, SliceAxis::z}) {
    const int a = static_cast<int>(axis);
    const int index = g.dims()[a] / 2;
    const SliceImage img = renderSlice(map, axis, index);
    const int ua = axis == SliceAxis::x ? 1 : 0, va = axis == SliceAxis::z ? 1 : 2;
    ASSERT_EQ(img.columns, g.dims()[ua]);
    ASSERT_EQ(img.rows, g.dims()[va]);
    EXPECT_GE(img.columns * img.voxel_px, 400);
    std::size_t medial_seen = 0;
    for (int v = 0; v < img.rows; ++v)
      for (int u = 0; u < img.columns; ++u) {
        Vec3i ijk;
        ijk[a] = index;
        ijk[ua] = u;
        ijk[va] = v;
        const std::size_t id = g.linear(ijk);
        const Rgb expect = map.occupied(id) ? kObstacleRgb
                           : map.medial(id) ? kMedialRgb
                                            : heatColour(map.distance()[id] / max_c);
        ASSERT_EQ(img.voxelPixel(u, v), expect) << "axis " << a << " voxel " << ijk.transpose();
        medial_seen += map.medial(id);
      }
    EXPECT_GT(medial_seen, 0u) << "axis " << a;
  }
}

TEST(SliceImage, LegendTextFitsBesideTheBar) {
  const VoxelMap map = room();
  const SliceImage img = renderSlice(map, SliceAxis::z, map.grid().dims().z() / 2);
  // Right of the slice and the colour bar (16 pixels, 10 after the slice): only the labels.
  const int labels_x = img.slice_x + img.columns * img.voxel_px + 10 + 16;
  int x1 = 0, y0 = img.height, y1 = 0, grey = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = labels_x; x < img.width; ++x) {
      const Rgb p = img.pixel(x, y);
      if (p == kBackgroundRgb) continue;
      EXPECT_TRUE(p[0] == p[1] && p[1] == p[2]) << "white text on black: " << x << "," << y;
      x1 = std::max(x1, x + 1);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y + 1);
      grey += p[0] < 255;
    }
  ASSERT_GT(x1, 0) << "no labels";
  EXPECT_GT(grey, 0) << "anti-aliased";
  // The widest label ("obstacle") ends inside the picture, before its margin.
  EXPECT_LE(x1, img.width - 8);
  EXPECT_GE(img.width - labels_x, Canvas::textWidth("obstacle") + 6);
  EXPECT_GE(y0, img.slice_y);
  EXPECT_LE(y1, img.height - 8);
}

TEST(SliceImage, BadIndexMessage) {
  const VoxelMap map = room();
  try {
    (void)renderSlice(map, SliceAxis::y, 9);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "slice index 9 along y is outside the grid (0..8)");
  }
}

TEST(SlicePng, FilesAreValidPngsOfTheImageSize) {
  const VoxelMap map = room();
  const auto dir = std::filesystem::temp_directory_path() / "voxprm_slice_png_test";
  std::filesystem::remove_all(dir);
  const auto files = writeSlicePngs(map, dir / "sub", "room");
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[2].filename(), "room_slice_z.png");
  const SliceImage z = renderSlice(map, SliceAxis::z, map.grid().dims().z() / 2);
  const std::string bytes = readFile(files[2], "png");
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) |
           (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) |
           static_cast<unsigned char>(bytes[at + 3]);
  };
  EXPECT_EQ(be32(16), static_cast<unsigned>(z.width));
  EXPECT_EQ(be32(20), static_cast<unsigned>(z.height));
  EXPECT_EQ(bytes[24], 8);  // bit depth
  EXPECT_EQ(bytes[25], 2);  // RGB
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
  EXPECT_EQ(encodePng(z), bytes);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace voxprm
