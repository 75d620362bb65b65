#pragma once
// A small RGB raster for plots: rectangles, lines, and anti-aliased text (DejaVu Sans, rendered
// by FreeType from a copy of the font compiled into the library).
#include <cstdint>
#include <string>
#include <vector>

#include "voxprm/viz/slice_png.h"

namespace voxprm {

class Canvas {
 public:
  /// Text sizes in pixels per em: labels, and titles.
  static constexpr int kTextPx = 12;
  static constexpr int kTitlePx = 18;

  Canvas(int width, int height, Rgb background = {255, 255, 255});
  /// Draws over an existing image (e.g. a rendered slice).
  explicit Canvas(SliceImage image) : image_(std::move(image)) {}

  [[nodiscard]] int width() const { return image_.width; }
  [[nodiscard]] int height() const { return image_.height; }
  /// Pixels outside the canvas are ignored.
  void set(int x, int y, Rgb c);
  /// Fills the closed rectangle [x0, x1] x [y0, y1] (any corner order).
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);
  void strokeRect(int x0, int y0, int x1, int y1, Rgb c);
  /// Bresenham line.
  void line(int x0, int y0, int x1, int y1, Rgb c);
  /// Text (UTF-8; one line) at `px` pixels per em, its box's top-left corner at (x, y): glyph
  /// coverage is blended over the canvas, within the box [x, x + textWidth(s, px)) x
  /// [y, y + textHeight(px)) only (ink beyond the advance widths is clipped). The baseline is
  /// at y + the font's ascent.
  void text(int x, int y, const std::string& s, Rgb c, int px = kTextPx);
  /// The width of text(s, px)'s box: the glyphs' advances, kerning included (0 for "").
  [[nodiscard]] static int textWidth(const std::string& s, int px = kTextPx);
  /// The height of a text box at `px`: the font's ascent plus descent.
  [[nodiscard]] static int textHeight(int px = kTextPx);

  [[nodiscard]] const SliceImage& image() const { return image_; }
  /// Hands the image over (the canvas is left empty).
  [[nodiscard]] SliceImage release() && { return std::move(image_); }
  /// PNG bytes (encodePng).
  [[nodiscard]] std::string png() const { return encodePng(image_); }

 private:
  SliceImage image_;
};

}  // namespace voxprm
