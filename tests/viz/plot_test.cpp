#include "voxprm/viz/plot.h"

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>

#include "voxprm/viz/canvas.h"

namespace voxprm {
namespace {

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// The RGB pixels of PNG bytes (libpng's simplified reader; viz links libpng).
SliceImage decodePng(const std::string& png) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  SliceImage out;
  if (png_image_begin_read_from_memory(&image, png.data(), png.size()) == 0) return out;
  image.format = PNG_FORMAT_RGB;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  if (png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr) == 0) out = {};
  return out;
}

// The leftmost column with a coloured (not grey: not text, grid or frame) pixel; -1 if none.
int leftmostColour(const SliceImage& img) {
  int left = img.width;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < left; ++x) {
      const Rgb p = img.pixel(x, y);
      if (p[0] != p[1] || p[1] != p[2]) left = x;
    }
  return left == img.width ? -1 : left;
}

TEST(Canvas, DrawsRectanglesLinesAndText) {
  Canvas cv(40, 20);
  EXPECT_EQ(cv.image().pixel(5, 5), (Rgb{255, 255, 255}));
  cv.fillRect(2, 3, 4, 5, {10, 20, 30});
  EXPECT_EQ(cv.image().pixel(3, 4), (Rgb{10, 20, 30}));
  EXPECT_EQ(cv.image().pixel(5, 4), (Rgb{255, 255, 255}));
  cv.line(0, 19, 39, 19, {0, 0, 0});
  for (int x = 0; x < 40; ++x) ASSERT_EQ(cv.image().pixel(x, 19), (Rgb{0, 0, 0}));
  cv.set(-1, 100, {1, 2, 3});  // outside: ignored
  Canvas t(60, 20);
  t.text(1, 1, "Ab1", {0, 0, 0});
  int dark = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 60; ++x) dark += t.image().pixel(x, y) == Rgb{0, 0, 0};
  EXPECT_GT(dark, 10);
  EXPECT_GT(Canvas::textWidth("Ab1"), Canvas::textWidth("A"));
}

TEST(Plot, LinePlotSkipsNonPositiveValues) {
  const std::string png = renderLinePlotPng({{"s", {0, 1, 2, 3}, {1, 0, 10, 100}}}, "t", "x", "y");
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_GT(be32(png, 16), 500u);  // width: the 520-pixel plot area and the legend
  EXPECT_GT(be32(png, 20), 400u);  // height
}

TEST(Plot, AnIsolatedPointIsDrawn) {
  // y at x = 2 alone between non-positive values has no line to draw: it gets a marker, so
  // the picture differs from the one without it; a point beside a drawn line adds nothing.
  const auto plot = [](std::vector<double> y) {
    return renderLinePlotPng({{"s", {0, 1, 2, 3, 4}, std::move(y)}}, "t", "x", "y");
  };
  EXPECT_NE(plot({0, 0, 5, 0, 0}), plot({0, 0, 0, 0, 0}));
  EXPECT_NE(plot({1, 2, 0, 5, 0}), plot({1, 2, 0, 0, 0}));
  // The same axes either way (y in one decade): the line from x = 0 starts at the plot's left
  // edge, while the marker of a lone point there reaches 2 pixels further left.
  const int marker = leftmostColour(decodePng(plot({1, 0, 0, 0, 0})));
  ASSERT_GT(marker, 0);
  EXPECT_EQ(leftmostColour(decodePng(plot({1, 2, 0, 0, 0}))), marker + 2);
}

TEST(Plot, CanvasGrowsToFitLongLabels) {
  // The legend column, the title and the y axis' name are measured: the picture is wide enough
  // for each.
  const std::string name = "a sampler with a long name, medial-band (0.25 m)";
  const std::string title =
      "A title of the plot that is longer than the plot area is wide, at 18 px";
  const std::string png = renderLinePlotPng({{name, {0, 1}, {1, 10}}}, title, "x", "y");
  const int width = static_cast<int>(be32(png, 16));
  EXPECT_GE(width, 70 + 520 + 20 + 18 + Canvas::textWidth(name));
  EXPECT_GE(width, 10 + Canvas::textWidth(title, Canvas::kTitlePx));
  // Many series: the legend runs below the plot area and the picture grows with it.
  std::vector<LineSeries> many;
  for (int i = 0; i < 40; ++i) many.push_back({std::to_string(i), {0, 1}, {1, 2}});
  const std::string tall = renderLinePlotPng(many, "t", "x", "y");
  EXPECT_GE(static_cast<int>(be32(tall, 20)), 40 * Canvas::textHeight());
}

}  // namespace
}  // namespace voxprm
