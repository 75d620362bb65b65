#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace voxprm {

/// The q-quantile (0 <= q <= 1) with linear interpolation between order statistics; NaN for
/// no values.
[[nodiscard]] inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace voxprm
