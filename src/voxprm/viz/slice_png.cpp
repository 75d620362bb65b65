#include "voxprm/viz/slice_png.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <utility>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/viz/canvas.h"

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

/// A clearance in the world's units (the OMPL.app worlds are not in metres), 3 digits.
std::string clearanceLabel(double v) {
  if (!std::isfinite(v)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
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
  const bool finite = std::isfinite(max_c) && max_c > 0.0;
  // The colour bar's labels (top, middle, bottom) and the swatches' names.
  const std::string bar_labels[3] = {clearanceLabel(max_c),
                                     finite ? clearanceLabel(max_c / 2) : "inf",
                                     finite ? clearanceLabel(0.0) : "inf"};
  std::vector<std::pair<Rgb, std::string>> swatches = {{kObstacleRgb, "obstacle"},
                                                       {kMedialRgb, "medial"}};
  if (unknown_swatch) swatches.emplace_back(kUnknownRgb, "unknown");
  int label_w = 0;
  for (const auto& l : bar_labels) label_w = std::max(label_w, Canvas::textWidth(l));
  for (const auto& sw : swatches) label_w = std::max(label_w, Canvas::textWidth(sw.second));
  const int margin = 10, bar_w = 16, gap = 6, th = Canvas::textHeight();
  const int swatch_h = 12, swatch_step = std::max(swatch_h, th) + 4;
  const int slice_w = img.columns * img.voxel_px, slice_h = img.rows * img.voxel_px;
  img.slice_x = margin;
  img.slice_y = margin;
  img.width = margin + slice_w + margin + bar_w + gap + label_w + margin;
  // Swatches under the bar, each with its name centred on it.
  const int legend_h = 8 + static_cast<int>(swatches.size()) * swatch_step;
  // The gradient at least 120 pixels tall, and its three labels a line apart.
  const int bar_h = std::max(slice_h, std::max(120, 4 * th) + legend_h);
  img.height = margin + bar_h + margin;
  img.rgb.assign(static_cast<std::size_t>(img.width) * img.height * 3, 0);
  Canvas canvas(std::move(img));
  const SliceImage& out = canvas.image();
  auto fill = [&](int x, int y, int w, int h, Rgb c) {
    canvas.fillRect(x, y, x + w - 1, y + h - 1, c);
  };

  const double scale = finite ? 1.0 / max_c : 0.0;
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.columns; ++u) {
      Vec3i ijk;
      ijk[a] = index;
      ijk[ua] = u;
      ijk[va] = v;
      const Rgb c = colour(g.linear(ijk), finite, scale);
      fill(out.slice_x + u * out.voxel_px, out.slice_y + (out.rows - 1 - v) * out.voxel_px,
           out.voxel_px, out.voxel_px, c);
    }

  // Colour bar: top is the largest clearance, bottom 0; each label centred on its level, the
  // end ones kept within the bar.
  const int bar_x = out.slice_x + slice_w + margin, bar_y = margin;
  const int grad_h = bar_h - legend_h;
  for (int y = 0; y < grad_h; ++y)
    fill(bar_x, bar_y + y, bar_w, 1, heatColour(1.0 - y / std::max(1.0, grad_h - 1.0)));
  const Rgb white{255, 255, 255};
  const int tx = bar_x + bar_w + gap;
  canvas.text(tx, bar_y, bar_labels[0], white);
  canvas.text(tx, bar_y + grad_h / 2 - th / 2, bar_labels[1], white);
  canvas.text(tx, bar_y + grad_h - th, bar_labels[2], white);
  for (std::size_t i = 0; i < swatches.size(); ++i) {
    const int sy = bar_y + grad_h + 8 + static_cast<int>(i) * swatch_step;
    fill(bar_x, sy, bar_w, swatch_h, swatches[i].first);
    if (swatches[i].first == kUnknownRgb) {
      // An outline, so that the dark swatch shows on the black background.
      fill(bar_x, sy, bar_w, 1, kObstacleRgb);
      fill(bar_x, sy + swatch_h - 1, bar_w, 1, kObstacleRgb);
    }
    canvas.text(tx, sy + swatch_h / 2 - th / 2, swatches[i].second, white);
  }
  return std::move(canvas).release();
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
