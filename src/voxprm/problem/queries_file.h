#pragma once
// Query files (`voxprm query --queries`): one start/goal pair a line, 14 numbers
// "x y z qx qy qz qw  x y z qx qy qz qw", '#' starts a comment, blank lines are skipped.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "voxprm/core/types.h"

namespace voxprm {

/// One start/goal pair.
struct PoseQuery {
  Pose start, goal;
  std::size_t line{0};  ///< in the queries file (0 when not from a file)
};

/// Largest deviation from unit length accepted for a quaternion given as numbers.
inline constexpr double kQuaternionUnitTolerance = 1e-3;

/// x y z qx qy qz qw -> a pose with the quaternion normalized; `where` names the source.
/// @throws InputError "<where>: must be 7 finite numbers (x y z qx qy qz qw), got <value>" or
/// "<where>: quaternion (qx qy qz
///         qw) must have unit length, got norm <n>" (norm off 1 by more than
///         kQuaternionUnitTolerance).
[[nodiscard]] Pose poseFromNumbers(std::span<const double, 7> v, const std::string& where);

/// Reads a queries file. @throws InputError with one line naming the file:
///   "<file>:<line>: '<token>' is not a number",
///   "<file>:<line>: expected 14 numbers (start x y z qx qy qz qw, goal x y z qx qy qz qw), got
///   <n>", "<file>:<line> <start|goal>: ..." as poseFromNumbers,
///   "<file>: no queries (one start/goal pair of 14 numbers a line)"; or readFile's message.
[[nodiscard]] std::vector<PoseQuery> readQueries(const std::filesystem::path& file);

}  // namespace voxprm
