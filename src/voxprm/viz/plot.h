#pragma once
// Benchmark plots: time to solve per problem, one box per configuration, log scale.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "voxprm/viz/slice_png.h"

namespace voxprm {

/// A slice of the voxel map (renderSlice) with points and segments projected onto it along the
/// slice's axis: roadmap vertices as 3 x 3 squares, edges as lines, `path` as a thick line.
/// @throws InputError as renderSlice.
[[nodiscard]] std::string renderSliceWithRoadmapPng(
    const VoxelMap& map, SliceAxis axis, int index, const std::vector<Vec3>& points,
    const std::vector<std::array<Vec3, 2>>& segments, const std::vector<Vec3>& path);

/// One box: the values of one configuration on one problem.
struct BoxPlotGroup {
  std::string problem;
  std::string config;
  std::vector<double> values;
};

/// Renders a box plot (median, quartiles, whiskers at min/max) on a log10 y axis, problems
/// along x in order of first appearance, configurations coloured consistently with a legend.
/// Values <= 0 are drawn at the axis minimum. @return PNG bytes.
[[nodiscard]] std::string renderBoxPlotPng(const std::vector<BoxPlotGroup>& groups,
                                           const std::string& title);
/// One line of a line plot.
struct LineSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

/// Renders lines (one colour each, with a legend) on a linear x axis and a log10 y axis; points
/// with y <= 0 break the line. @return PNG bytes.
[[nodiscard]] std::string renderLinePlotPng(const std::vector<LineSeries>& series,
                                            const std::string& title, const std::string& x_label,
                                            const std::string& y_label);

/// renderBoxPlotPng written atomically to `file`.
void writeBoxPlotPng(const std::filesystem::path& file, const std::vector<BoxPlotGroup>& groups,
                     const std::string& title);

}  // namespace voxprm
