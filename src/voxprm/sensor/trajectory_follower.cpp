// Scan poses along a path at constant speed; trajectory_follower.h has the method. The arc
// length of scan k is computed from k directly (V k / rate), not summed, so that no rounding
// accumulates over a long path.
#include "voxprm/sensor/trajectory_follower.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "voxprm/core/error.h"
#include "voxprm/core/se3.h"

namespace voxprm {
namespace {

void requirePositive(const char* name, double v) {
  if (!(v > 0.0 && std::isfinite(v))) {
    std::ostringstream m;
    m << name << ": must be a finite number > 0, got " << v;
    throw InputError(m.str());
  }
}

}  // namespace

std::vector<TimedPose> scanPosesAlongPath(const std::vector<Pose>& path, double speed,
                                          double rate_hz) {
  if (path.empty()) throw InputError("trajectory: the path has no pose");
  requirePositive("trajectory speed", speed);
  requirePositive("trajectory scan rate", rate_hz);

  // cumulative[i]: arc length of the positions up to pose i.
  std::vector<double> cumulative(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    cumulative[i] = cumulative[i - 1] + (path[i].p - path[i - 1].p).norm();
  const double length = cumulative.back();
  const double step = speed / rate_hz;  // arc length between scans
  // The first k with k * step >= length (k = 0 for a path of length 0).
  const double last = std::ceil(length / step);
  if (!(last <= 1e8)) {
    std::ostringstream m;
    m << "trajectory: " << length << " units at " << step
      << " units per scan is more than 10^8 scans";
    throw InputError(m.str());
  }
  const auto scans = static_cast<std::size_t>(last) + 1;

  std::vector<TimedPose> out;
  out.reserve(scans);
  std::size_t seg = 0;  // the segment path[seg] -> path[seg + 1] holding s
  for (std::size_t k = 0; k < scans; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    const double s = speed * t;
    if (k + 1 == scans || s >= length) {
      out.emplace_back(t, path.back());
      continue;
    }
    if (k == 0) {  // the start pose, before any turn in place at the start
      out.emplace_back(t, path.front());
      continue;
    }
    // The segment with cumulative[seg] <= s < cumulative[seg + 1] (zero-length ones skipped).
    while (seg + 2 < path.size() && cumulative[seg + 1] <= s) ++seg;
    const double len = cumulative[seg + 1] - cumulative[seg];
    const double u = std::clamp((s - cumulative[seg]) / len, 0.0, 1.0);
    const Pose& a = path[seg];
    const Pose& b = path[seg + 1];
    out.emplace_back(t, Pose{a.p + u * (b.p - a.p), slerp(a.q, b.q, u)});
  }
  return out;
}

}  // namespace voxprm
