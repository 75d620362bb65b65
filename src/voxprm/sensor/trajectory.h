#pragma once
// Sensor trajectories in the TUM RGB-D format: one pose per line,
// `timestamp tx ty tz qx qy qz qw` (seconds; the sensor's position and orientation in the world,
// T_world_sensor), separated by spaces or tabs. '#' starts a comment to the end of the line;
// blank lines are skipped. Timestamps must increase strictly. A quaternion that is not of unit
// length is normalised (one already of unit length to rounding is kept as written, so that
// writing and reading again gives the same poses bit for bit); a zero one is refused.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/core/types.h"

namespace voxprm {

struct StampedPose {
  double time{0.0};  ///< seconds
  Pose pose;         ///< T_world_sensor
};

/// @throws InputError "<file>:<line>: ..." naming the line and the value: a wrong column count,
///         a non-numeric or non-finite value, a zero quaternion, a timestamp that does not
///         increase; "trajectory file '<file>' has no poses"; or the file cannot be read.
[[nodiscard]] std::vector<StampedPose> readTrajectory(const std::filesystem::path& file);

/// Parses a trajectory's text; `name` stands for the file name in messages.
[[nodiscard]] std::vector<StampedPose> parseTrajectory(std::string_view text,
                                                       const std::string& name);

/// The TUM text of `poses`, each number in the shortest form that reads back exactly.
/// @pre finite values, unit quaternions, strictly increasing times
[[nodiscard]] std::string formatTrajectory(const std::vector<StampedPose>& poses);

/// Writes formatTrajectory(poses) atomically. @throws InputError when it cannot be written.
void writeTrajectory(const std::filesystem::path& file, const std::vector<StampedPose>& poses);

}  // namespace voxprm
