#pragma once
// Plots drawn on a Canvas: a voxel slice with a roadmap and path over it, and line plots
// (`voxprm density`). The benchmark's charts are report.html's (voxprm/scene/bench_report.h).
#include <array>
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

}  // namespace voxprm
