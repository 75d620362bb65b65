#pragma once
// Benchmark plots: time to solve per problem, one box per configuration, log scale.
#include <filesystem>
#include <string>
#include <vector>

namespace voxprm {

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
/// renderBoxPlotPng written atomically to `file`.
void writeBoxPlotPng(const std::filesystem::path& file, const std::vector<BoxPlotGroup>& groups,
                     const std::string& title);

}  // namespace voxprm
