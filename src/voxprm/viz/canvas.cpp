#include "voxprm/viz/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "voxprm/core/error.h"

#define STB_EASY_FONT_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace voxprm {

Canvas::Canvas(int width, int height, Rgb background) {
  VOXPRM_DEMAND(width > 0 && height > 0, "canvas size must be positive");
  image_.width = width;
  image_.height = height;
  image_.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < image_.rgb.size(); i += 3)
    std::copy(background.begin(), background.end(), image_.rgb.begin() + static_cast<long>(i));
}

void Canvas::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
  const std::size_t at = 3 * (static_cast<std::size_t>(y) * image_.width + x);
  image_.rgb[at] = c[0];
  image_.rgb[at + 1] = c[1];
  image_.rgb[at + 2] = c[2];
}

void Canvas::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image_.width - 1);
  y1 = std::min(y1, image_.height - 1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) set(x, y, c);
}

void Canvas::strokeRect(int x0, int y0, int x1, int y1, Rgb c) {
  line(x0, y0, x1, y0, c);
  line(x1, y0, x1, y1, c);
  line(x1, y1, x0, y1, c);
  line(x0, y1, x0, y0, c);
}

void Canvas::line(int x0, int y0, int x1, int y1, Rgb c) {
  const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
  const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  while (true) {
    set(x0, y0, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void Canvas::text(int x, int y, const std::string& s, Rgb c, int scale) {
  // stb_easy_font emits axis-aligned quads (4 vertices of 16 bytes: x, y, z floats + colour).
  std::vector<char> buffer(s.size() * 270 + 64);
  std::string copy = s;
  unsigned char colour[4] = {c[0], c[1], c[2], 255};
  const int quads = stb_easy_font_print(0, 0, copy.data(), colour, buffer.data(),
                                        static_cast<int>(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    const auto* v = reinterpret_cast<const float*>(buffer.data() + q * 64);
    const float qx0 = v[0], qy0 = v[1], qx1 = v[8], qy1 = v[9];  // vertices 0 and 2
    fillRect(x + static_cast<int>(std::lround(qx0 * scale)),
             y + static_cast<int>(std::lround(qy0 * scale)),
             x + static_cast<int>(std::lround(qx1 * scale)) - 1,
             y + static_cast<int>(std::lround(qy1 * scale)) - 1, c);
  }
}

int Canvas::textWidth(const std::string& s, int scale) {
  std::string copy = s;
  return stb_easy_font_width(copy.data()) * scale;
}

}  // namespace voxprm
