#pragma once
// Sensor poses along a planned path driven at constant speed: where the sensor is at each scan.
//
// The path (poses, e.g. a plan's) is followed by the arc length of its positions: s(t) = V t
// along the polyline of positions, from the first pose at t = 0. Inside a segment that s falls
// in, the position is interpolated linearly and the rotation by slerp (the shorter arc, as
// core/se3.h's slerp), both with the same fraction of the segment's length. A segment of zero
// length (a turn in place) takes no time: its rotation is done at once, so a scan never falls
// inside it (the scan at t = 0 is the first pose, before any such turn). The robot stops at the
// path's end; scans are taken at t_k = k / rate for k = 0, 1,
// ..., up to the first t_k at which it has arrived (V t_k >= L, L the path's length), which
// sees the last pose. So consecutive scans are V / rate apart along the path, except the last,
// which is at most that; a path of length 0 gives one scan at t = 0, of its last pose.
// Cost: O(poses + scans).
#include <utility>
#include <vector>

#include "voxprm/core/types.h"

namespace voxprm {

/// (timestamp in seconds from the start, X_world_sensor) of each scan.
using TimedPose = std::pair<double, Pose>;

/// The scan poses along `path` at `speed` (world units per second) and `rate_hz` scans per
/// second. @throws InputError for an empty path, a speed or rate that is not a finite number
/// > 0, or more than 10^8 scans
[[nodiscard]] std::vector<TimedPose> scanPosesAlongPath(const std::vector<Pose>& path, double speed,
                                                        double rate_hz = 10.0);

}  // namespace voxprm
