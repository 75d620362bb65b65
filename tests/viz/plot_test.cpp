#include "voxprm/viz/plot.h"

#include <gtest/gtest.h>

#include "voxprm/viz/canvas.h"

namespace voxprm {
namespace {

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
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

}  // namespace
}  // namespace voxprm
