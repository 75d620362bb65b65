#include "voxprm/viz/canvas.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

namespace voxprm {
namespace {

constexpr Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0};

// The bounding box [x0, x1) x [y0, y1) of the pixels that differ from `background`; empty
// (x0 >= x1) when none does.
struct Ink {
  int x0{1 << 30}, y0{1 << 30}, x1{-1}, y1{-1};
  int pixels{0};
};
Ink ink(const SliceImage& img, Rgb background) {
  Ink box;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.pixel(x, y) != background) {
        box.x0 = std::min(box.x0, x);
        box.y0 = std::min(box.y0, y);
        box.x1 = std::max(box.x1, x + 1);
        box.y1 = std::max(box.y1, y + 1);
        ++box.pixels;
      }
  return box;
}

TEST(CanvasText, WidthIsZeroForNothingAndGrowsWithTheString) {
  EXPECT_EQ(Canvas::textWidth(""), 0);
  EXPECT_EQ(Canvas::textWidth("", Canvas::kTitlePx), 0);
  const std::string s = "clearance (m) 0.25";
  int previous = 0;
  for (std::size_t n = 1; n <= s.size(); ++n) {
    const int w = Canvas::textWidth(s.substr(0, n));
    EXPECT_GT(w, previous) << s.substr(0, n);
    previous = w;
  }
  EXPECT_GT(Canvas::textWidth(s, Canvas::kTitlePx), Canvas::textWidth(s));
  // Labels about 11-12 pixels per em: a line of 13-16 pixels (ascent plus descent).
  EXPECT_GE(Canvas::textHeight(), 13);
  EXPECT_LE(Canvas::textHeight(), 16);
  EXPECT_GT(Canvas::textHeight(Canvas::kTitlePx), Canvas::textHeight());
}

TEST(CanvasText, TheEmbeddedProportionalFontIsUsed) {
  // DejaVu Sans: 'W' is 2025 units wide, 'i' 569 (of 2048 per em). stb_easy_font's are 7 and 3
  // pixels, a monospaced font's equal: both fail these.
  EXPECT_GE(Canvas::textWidth("W"), 3 * Canvas::textWidth("i"));
  EXPECT_NEAR(Canvas::textWidth("W", 100), 2025 * 100 / 2048, 2);
  EXPECT_NEAR(Canvas::textWidth("i", 100), 569 * 100 / 2048, 2);
  // Its digits all have the same advance (1303 units), as tick labels want.
  EXPECT_EQ(Canvas::textWidth("0123456789"), 10 * Canvas::textWidth("0"));
}

TEST(CanvasText, InkStaysInsideTheTextBox) {
  // Ascenders, descenders, a negative left side bearing ('j' first) and accents.
  for (const std::string s : {"jWgy|", "Åpq_ fj", "0.000123 m", "\xc3\xa9t\xc3\xa9 j", "x"}) {
    for (const int px : {Canvas::kTextPx, Canvas::kTitlePx, 7}) {
      Canvas cv(160, 60);
      const int x = 11, y = 9;
      cv.text(x, y, s, kBlack, px);
      const Ink box = ink(cv.image(), kWhite);
      ASSERT_GT(box.pixels, 0) << s;
      EXPECT_GE(box.x0, x) << s << " at " << px;
      EXPECT_LE(box.x1, x + Canvas::textWidth(s, px)) << s << " at " << px;
      EXPECT_GE(box.y0, y) << s << " at " << px;
      EXPECT_LE(box.y1, y + Canvas::textHeight(px)) << s << " at " << px;
    }
  }
  // Partly or wholly off the canvas: clipped, no crash.
  Canvas cv(30, 20);
  cv.text(-7, -5, "Wig", kBlack);
  cv.text(25, 15, "Wig", kBlack);
  cv.text(-500, 300, "Wig", kBlack);
  const Ink box = ink(cv.image(), kWhite);
  EXPECT_GT(box.pixels, 0);
}

TEST(CanvasText, TextAdvancesAsTextWidthSays) {
  // The rightmost ink of "l" x n moves by exactly one advance per glyph (no kerning between
  // 'l's), so text() places glyphs where textWidth() measures them.
  auto rightmost = [](const std::string& s) {
    Canvas cv(200, 30);
    cv.text(5, 5, s, kBlack);
    return ink(cv.image(), kWhite).x1;
  };
  const int advance = Canvas::textWidth("ll") - Canvas::textWidth("l");
  EXPECT_GT(advance, 0);
  for (int n = 1; n < 8; ++n)
    EXPECT_EQ(rightmost(std::string(n + 1, 'l')) - rightmost(std::string(n, 'l')), advance) << n;
  // Right-aligning at a column: the ink ends at or just before it.
  Canvas cv(200, 30);
  const std::string label = "1000";
  cv.text(150 - Canvas::textWidth(label), 5, label, kBlack);
  const Ink box = ink(cv.image(), kWhite);
  EXPECT_LE(box.x1, 150);
  EXPECT_GE(box.x1, 147);
}

TEST(CanvasText, GlyphsAreAntiAliasedAndBlended) {
  Canvas cv(120, 30, {0, 0, 255});
  cv.text(4, 4, "Sample 0.5 m", {255, 0, 0});
  int partial = 0, full = 0;
  for (int y = 0; y < cv.height(); ++y)
    for (int x = 0; x < cv.width(); ++x) {
      const Rgb p = cv.image().pixel(x, y);
      // Every pixel is a mix of the ink (red) and the background (blue) by one coverage.
      ASSERT_EQ(p[1], 0) << x << "," << y;
      ASSERT_NEAR(p[0] + p[2], 255, 1) << x << "," << y;
      partial += p[0] > 0 && p[0] < 255;
      full += p[0] == 255;
    }
  EXPECT_GT(partial, 20);  // edges between ink and background
  EXPECT_GT(full, 5);      // hinted stems are fully covered
}

TEST(CanvasText, OutputIsDeterministicAcrossCallsAndThreads) {
  auto draw = [] {
    Canvas cv(220, 50);
    cv.text(3, 2, "voxprm: density vs clearance", {20, 40, 60}, Canvas::kTitlePx);
    cv.text(3, 28, "0.01 0.1 1 10 100 \xce\xbc", {200, 0, 0});
    return cv.png();
  };
  const std::string reference = draw();
  EXPECT_EQ(draw(), reference);
  std::vector<std::string> out(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < out.size(); ++t)
    threads.emplace_back([&out, &draw, t] {
      for (int i = 0; i < 20; ++i) out[t] = draw();
      (void)Canvas::textWidth("sizes " + std::to_string(10 + t), static_cast<int>(10 + t));
    });
  for (auto& th : threads) th.join();
  for (const auto& o : out) EXPECT_EQ(o, reference);
}

}  // namespace
}  // namespace voxprm
