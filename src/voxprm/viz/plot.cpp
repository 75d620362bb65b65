#include "voxprm/viz/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "voxprm/viz/canvas.h"

namespace voxprm {
namespace {

// A qualitative palette (Okabe-Ito, then Tableau) that stays distinguishable in print.
constexpr Rgb kPalette[] = {{0, 114, 178},   {230, 159, 0}, {0, 158, 115},   {204, 121, 167},
                            {86, 180, 233},  {213, 94, 0},  {240, 228, 66},  {0, 0, 0},
                            {148, 103, 189}, {140, 86, 75}, {127, 127, 127}, {188, 189, 34},
                            {23, 190, 207},  {214, 39, 40}};

// A log10 y axis over decades [lmin, lmax] drawn from pixel row top (lmax) to top + height (lmin).
struct LogAxis {
  double lmin, lmax;
  int top, height;
  [[nodiscard]] int pixel(double v) const {
    const double l = v > 0 ? std::log10(v) : lmin;
    const double t = std::clamp((l - lmin) / (lmax - lmin), 0.0, 1.0);
    return top + height - static_cast<int>(std::lround(t * height));
  }
  // The decade labels, bottom to top.
  [[nodiscard]] std::vector<std::string> labels() const {
    std::vector<std::string> out;
    for (double d = lmin; d <= lmax + 1e-9; d += 1) {
      char label[32];
      std::snprintf(label, sizeof label, "%g", std::pow(10.0, d));
      out.emplace_back(label);
    }
    return out;
  }
  // A grid line and a label per decade, labels right-aligned left of `left` and centred on
  // their line.
  void draw(Canvas& cv, int left, int width) const {
    const auto text = labels();
    for (std::size_t i = 0; i < text.size(); ++i) {
      const int y = pixel(std::pow(10.0, lmin + static_cast<double>(i)));
      cv.line(left, y, left + width, y, {220, 220, 220});
      cv.text(left - 8 - Canvas::textWidth(text[i]), y - Canvas::textHeight() / 2, text[i],
              {0, 0, 0});
    }
  }
};

}  // namespace

std::string renderLinePlotPng(const std::vector<LineSeries>& series, const std::string& title,
                              const std::string& x_label, const std::string& y_label) {
  double x0 = 1e300, x1 = -1e300, lo = 1e300, hi = -1e300;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      if (s.y[i] > 0) {
        lo = std::min(lo, s.y[i]);
        hi = std::max(hi, s.y[i]);
      }
    }
  if (x0 >= x1) x0 = 0, x1 = 1;
  if (lo > hi) lo = 0.1, hi = 10;
  const double lmin = std::floor(std::log10(lo)),
               lmax = std::max(lmin + 1, std::ceil(std::log10(hi)));
  // Layout, top to bottom: the title, the y axis' name, the plot (the decade labels left of it,
  // the legend right of it), the x ticks' labels, the x axis' name.
  const int th = Canvas::textHeight(), title_h = Canvas::textHeight(Canvas::kTitlePx);
  const int title_y = 10, y_label_y = title_y + title_h + 8;
  const int top = y_label_y + th + th / 2 + 4, plot_w = 520, plot_h = 360;
  const LogAxis y_axis{lmin, lmax, top, plot_h};
  int left = 70;
  for (const auto& l : y_axis.labels()) left = std::max(left, Canvas::textWidth(l) + 8 + 10);
  const int legend_step = th + 4, legend_x = left + plot_w + 20;
  int legend_w = 0;
  for (const auto& s : series) legend_w = std::max(legend_w, 18 + Canvas::textWidth(s.name) + 12);
  const int tick_y = top + plot_h + th / 2 + 4, x_label_y = tick_y + th + 4;
  const int width = std::max({legend_x + legend_w, left + plot_w + 20,
                              10 + Canvas::textWidth(title, Canvas::kTitlePx) + 10,
                              left + plot_w / 2 + Canvas::textWidth(x_label) / 2 + 10,
                              4 + Canvas::textWidth(y_label) + 10});
  const int height =
      std::max(x_label_y + th + 8, top + static_cast<int>(series.size()) * legend_step + 8);
  Canvas cv(width, height);
  const Rgb black{0, 0, 0};
  cv.text(10, title_y, title, black, Canvas::kTitlePx);
  auto px = [&](double x) {
    return left + static_cast<int>(std::lround((x - x0) / (x1 - x0) * plot_w));
  };
  auto py = [&](double y) { return y_axis.pixel(y); };
  y_axis.draw(cv, left, plot_w);
  for (int i = 0; i <= 4; ++i) {
    const double x = x0 + (x1 - x0) * i / 4;
    char label[32];
    std::snprintf(label, sizeof label, "%.3g", x);
    cv.text(px(x) - Canvas::textWidth(label) / 2, tick_y, label, black);
  }
  cv.text(left + plot_w / 2 - Canvas::textWidth(x_label) / 2, x_label_y, x_label, black);
  cv.text(4, y_label_y, y_label, black);
  cv.strokeRect(left, top, left + plot_w, top + plot_h, black);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Rgb col = kPalette[k % std::size(kPalette)];
    const auto& s = series[k];
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 1; i < n; ++i)
      if (s.y[i - 1] > 0 && s.y[i] > 0) {
        cv.line(px(s.x[i - 1]), py(s.y[i - 1]), px(s.x[i]), py(s.y[i]), col);
        cv.line(px(s.x[i - 1]), py(s.y[i - 1]) + 1, px(s.x[i]), py(s.y[i]) + 1, col);
      }
    // A point with no drawn neighbour on either side would draw nothing: a 5 x 5 square.
    for (std::size_t i = 0; i < n; ++i) {
      const bool left_drawn = i > 0 && s.y[i - 1] > 0, right_drawn = i + 1 < n && s.y[i + 1] > 0;
      if (s.y[i] > 0 && !left_drawn && !right_drawn)
        cv.fillRect(px(s.x[i]) - 2, py(s.y[i]) - 2, px(s.x[i]) + 2, py(s.y[i]) + 2, col);
    }
    const int ly = top + static_cast<int>(k) * legend_step;
    cv.fillRect(legend_x, ly, legend_x + 12, ly + 10, col);
    cv.text(legend_x + 18, ly + 5 - th / 2, s.name, black);
  }
  return cv.png();
}

std::string renderSliceWithRoadmapPng(const VoxelMap& map, SliceAxis axis, int index,
                                      const std::vector<Vec3>& points,
                                      const std::vector<std::array<Vec3, 2>>& segments,
                                      const std::vector<Vec3>& path) {
  Canvas cv(renderSlice(map, axis, index));
  const SliceImage& img = cv.image();
  // The slice's (u, v) axes as in renderSlice: (i, j) for z, (i, k) for y, (j, k) for x.
  const int a = static_cast<int>(axis);
  const int ua = a == 0 ? 1 : 0, va = a == 2 ? 1 : 2;
  auto pixel = [&](const Vec3& p) {
    const Vec3 q = map.grid().toIndexSpace(p);
    const int x = img.slice_x + static_cast<int>(std::lround(q[ua] * img.voxel_px));
    const int y = img.slice_y + static_cast<int>(std::lround((img.rows - q[va]) * img.voxel_px));
    return std::array<int, 2>{x, y};
  };
  const Rgb edge{255, 140, 0}, vertex{255, 255, 0}, route{255, 0, 255};
  for (const auto& s : segments) {
    const auto p0 = pixel(s[0]), p1 = pixel(s[1]);
    cv.line(p0[0], p0[1], p1[0], p1[1], edge);
  }
  for (const Vec3& p : points) {
    const auto c = pixel(p);
    cv.fillRect(c[0] - 1, c[1] - 1, c[0] + 1, c[1] + 1, vertex);
  }
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto p0 = pixel(path[i - 1]), p1 = pixel(path[i]);
    for (int d = -1; d <= 1; ++d) cv.line(p0[0] + d, p0[1], p1[0] + d, p1[1], route);
  }
  return cv.png();
}

}  // namespace voxprm
