#include "voxprm/viz/slice_png.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"

namespace voxprm {

Rgb heatColour(double t) {
  static constexpr double kStops[5][3] = {
      {30, 20, 90}, {40, 120, 240}, {40, 210, 140}, {245, 200, 40}, {210, 30, 20}};
  if (!(t >= 0.0)) t = 0.0;  // also NaN
  t = std::min(t, 1.0) * 4.0;
  const int s = std::min(static_cast<int>(t), 3);
  const double f = t - s;
  Rgb c;
  for (int a = 0; a < 3; ++a)
    c[a] = static_cast<std::uint8_t>(
        std::lround(kStops[s][a] + f * (kStops[s + 1][a] - kStops[s][a])));
  return c;
}

namespace {

// A 3 x 5 bitmap font: each glyph is 5 rows of 3 bits (most significant bit on the left).
struct Glyph {
  char c;
  std::uint8_t rows[5];
};
constexpr Glyph kFont[] = {
    {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}}, {'3', {7, 1, 7, 1, 7}},
    {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}}, {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}},
    {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}},
    {'+', {0, 2, 7, 2, 0}}, {'m', {0, 0, 7, 7, 5}}, {'e', {3, 5, 7, 4, 3}}, {'i', {2, 0, 2, 2, 2}},
    {'n', {0, 0, 6, 5, 5}}, {'f', {3, 2, 7, 2, 2}}, {'a', {0, 3, 5, 5, 3}}, {'b', {4, 4, 6, 5, 6}},
    {'c', {0, 3, 4, 4, 3}}, {'d', {1, 1, 3, 5, 3}}, {'l', {6, 2, 2, 2, 7}}, {'o', {0, 2, 5, 5, 2}},
    {'s', {3, 4, 2, 1, 6}}, {'t', {2, 7, 2, 2, 3}}, {'u', {0, 0, 5, 5, 3}}, {'k', {4, 5, 6, 5, 5}},
    {'w', {0, 0, 5, 7, 5}}};
constexpr int kFontScale = 2;

class Canvas {
 public:
  Canvas(SliceImage& img) : img_(img) {}
  void fill(int x0, int y0, int w, int h, const Rgb& c) {
    for (int y = std::max(y0, 0); y < std::min(y0 + h, img_.height); ++y)
      for (int x = std::max(x0, 0); x < std::min(x0 + w, img_.width); ++x) {
        const std::size_t at = 3 * (static_cast<std::size_t>(y) * img_.width + x);
        img_.rgb[at] = c[0];
        img_.rgb[at + 1] = c[1];
        img_.rgb[at + 2] = c[2];
      }
  }
  // Draws text with its top-left corner at (x, y); unknown characters are blank.
  void text(int x, int y, const std::string& s, const Rgb& c) {
    for (char ch : s) {
      for (const Glyph& g : kFont)
        if (g.c == ch)
          for (int r = 0; r < 5; ++r)
            for (int b = 0; b < 3; ++b)
              if (g.rows[r] & (4 >> b))
                fill(x + b * kFontScale, y + r * kFontScale, kFontScale, kFontScale, c);
      x += 4 * kFontScale;
    }
  }

 private:
  SliceImage& img_;
};

std::string metres(double v) {
  if (!std::isfinite(v)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g m", v);
  return buf;
}

}  // namespace

namespace {

/// renderSlice's drawing, with the colour of slice voxel id given by colour(id).
template <class Colour>
SliceImage drawSlice(const GridGeometry& g, SliceAxis axis, int index, double max_c,
                     bool unknown_swatch, Colour&& colour) {
  const int a = static_cast<int>(axis);
  if (index < 0 || index >= g.dims()[a])
    throw InputError("slice index " + std::to_string(index) + " along " + std::string(1, "xyz"[a]) +
                     " is outside the grid (0.." + std::to_string(g.dims()[a] - 1) + ")");
  const int ua = axis == SliceAxis::x ? 1 : 0, va = axis == SliceAxis::z ? 1 : 2;
  SliceImage img;
  img.columns = g.dims()[ua];
  img.rows = g.dims()[va];
  img.voxel_px = std::max(1, 512 / std::max(img.columns, img.rows));
  const int margin = 10, bar_w = 16, label_w = 12 * 4 * kFontScale;
  const int slice_w = img.columns * img.voxel_px, slice_h = img.rows * img.voxel_px;
  img.slice_x = margin;
  img.slice_y = margin;
  img.width = margin + slice_w + margin + bar_w + 6 + label_w;
  const int legend_h = unknown_swatch ? 58 : 40;  // swatches under the bar
  const int bar_h = std::max(slice_h, 120 + legend_h);
  img.height = margin + bar_h + margin;
  img.rgb.assign(static_cast<std::size_t>(img.width) * img.height * 3, 0);
  Canvas canvas(img);

  const bool finite = std::isfinite(max_c) && max_c > 0.0;
  const double scale = finite ? 1.0 / max_c : 0.0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.columns; ++u) {
      Vec3i ijk;
      ijk[a] = index;
      ijk[ua] = u;
      ijk[va] = v;
      const Rgb c = colour(g.linear(ijk), finite, scale);
      canvas.fill(img.slice_x + u * img.voxel_px, img.slice_y + (img.rows - 1 - v) * img.voxel_px,
                  img.voxel_px, img.voxel_px, c);
    }

  // Colour bar: top is the largest clearance, bottom 0.
  const int bar_x = img.slice_x + slice_w + margin, bar_y = margin;
  const int grad_h = bar_h - legend_h;
  for (int y = 0; y < grad_h; ++y)
    canvas.fill(bar_x, bar_y + y, bar_w, 1, heatColour(1.0 - y / std::max(1.0, grad_h - 1.0)));
  const Rgb white{255, 255, 255};
  const int tx = bar_x + bar_w + 6, th = 5 * kFontScale;
  canvas.text(tx, bar_y, metres(max_c), white);
  canvas.text(tx, bar_y + grad_h / 2 - th / 2, finite ? metres(max_c / 2) : "inf", white);
  canvas.text(tx, bar_y + grad_h - th, finite ? metres(0.0) : "inf", white);
  const int sw_y = bar_y + grad_h + 8;
  canvas.fill(bar_x, sw_y, bar_w, 12, kObstacleRgb);
  canvas.text(tx, sw_y + 1, "obstacle", white);
  canvas.fill(bar_x, sw_y + 18, bar_w, 12, kMedialRgb);
  canvas.text(tx, sw_y + 19, "medial", white);
  if (unknown_swatch) {
    canvas.fill(bar_x, sw_y + 36, bar_w, 12, kUnknownRgb);
    // An outline, so that the dark swatch shows on the black background.
    canvas.fill(bar_x, sw_y + 36, bar_w, 1, kObstacleRgb);
    canvas.fill(bar_x, sw_y + 47, bar_w, 1, kObstacleRgb);
    canvas.text(tx, sw_y + 37, "unknown", white);
  }
  return img;
}

}  // namespace

SliceImage renderSlice(const VoxelMap& map, SliceAxis axis, int index) {
  const auto dist = map.distance();
  const auto flags = map.flags();
  return drawSlice(map.grid(), axis, index, map.stats().max_clearance_m, false,
                   [&](std::size_t id, bool finite, double scale) {
                     if (flags[id] & kVoxelOccupied) return kObstacleRgb;
                     if (flags[id] & kVoxelMedial) return kMedialRgb;
                     return heatColour(finite ? dist[id] * scale : 1.0);
                   });
}

SliceImage renderSlice(const VoxelField& field, SliceAxis axis, int index, double max_clearance,
                       const std::function<bool(std::size_t)>& unknown) {
  return drawSlice(field.grid(), axis, index, max_clearance, static_cast<bool>(unknown),
                   [&](std::size_t id, bool finite, double scale) {
                     if (unknown && unknown(id)) return kUnknownRgb;
                     if (field.occupied(id)) return kObstacleRgb;
                     if (field.medial(id)) return kMedialRgb;
                     return heatColour(finite ? field.voxelDistance(id) * scale : 1.0);
                   });
}

std::string encodePng(const SliceImage& image) {
  VOXPRM_DEMAND(image.width > 0 && image.height > 0 &&
                    image.rgb.size() == static_cast<std::size_t>(image.width) * image.height * 3,
                "image size mismatch");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  VOXPRM_DEMAND(png != nullptr, "png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  std::string out;
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    VOXPRM_DEMAND(false, "libpng failed to encode an image");
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() + 3 * static_cast<std::size_t>(y) * image.width);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::vector<std::filesystem::path> writeSlicePngs(const VoxelMap& map,
                                                  const std::filesystem::path& dir,
                                                  const std::string& stem,
                                                  const std::optional<Vec3>& at_world) {
  (void)createFolder(dir);
  Vec3i at = map.grid().dims() / 2;
  if (at_world) {
    const auto id = map.grid().linearAt(*at_world);
    if (id) at = map.grid().voxel(*id);
  }
  std::vector<std::filesystem::path> files;
  for (int a = 0; a < 3; ++a) {
    const auto file = dir / (stem + "_slice_" + std::string(1, "xyz"[a]) + ".png");
    writeFileAtomic(file, encodePng(renderSlice(map, static_cast<SliceAxis>(a), at[a])));
    files.push_back(file);
  }
  return files;
}

}  // namespace voxprm
