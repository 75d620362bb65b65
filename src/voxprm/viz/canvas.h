#pragma once
// A small RGB raster for plots: rectangles, lines, and text (stb_easy_font's ASCII glyphs).
#include <cstdint>
#include <string>
#include <vector>

#include "voxprm/viz/slice_png.h"

namespace voxprm {

class Canvas {
 public:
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
  /// Text with its top-left corner at (x, y); glyphs about 6 x 7 pixels times `scale`.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1);
  /// Width in pixels of text(s, scale).
  [[nodiscard]] static int textWidth(const std::string& s, int scale = 1);

  [[nodiscard]] const SliceImage& image() const { return image_; }
  /// PNG bytes (encodePng).
  [[nodiscard]] std::string png() const { return encodePng(image_); }

 private:
  SliceImage image_;
};

}  // namespace voxprm
