#pragma once
// OMPL.app rigid-body problems (.cfg), read exactly as OMPL.app reads them
// (data/omplapp/README.md lists the facts this code follows).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voxprm/core/types.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm {

/// The raw contents of a cfg file: [section] key = value, with line numbers.
struct CfgEntry {
  std::string section;
  std::string key;
  std::string value;
  int line{0};
};

/// A rigid-body planning problem.
struct Problem {
  std::string name;                  ///< [problem] name, else the cfg's stem
  std::filesystem::path cfg_path;    ///< the cfg file (empty when built in code)
  std::filesystem::path robot_path;  ///< resolved relative to the cfg's folder
  std::filesystem::path world_path;

  /// Robot mesh in its own frame, shifted so that the reference point (OMPL.app's vertex mean)
  /// is the origin. A Pose places this frame in the world.
  TriangleMesh robot;
  /// The reference point in the robot file's coordinates (what was subtracted).
  Vec3 robot_reference{Vec3::Zero()};
  /// Environment mesh, world frame, not shifted.
  TriangleMesh world;
  std::size_t robot_degenerate_dropped{0};
  std::size_t world_degenerate_dropped{0};

  Pose start;
  Pose goal;
  /// volume.min/max as written in the cfg.
  Aabb volume_cfg;
  /// The state-space position bounds: volume grown to contain start and goal (as OMPL.app).
  Aabb bounds;

  double time_limit_s{0.0};           ///< [benchmark] time_limit (0 when absent)
  int run_count{0};                   ///< [benchmark] run_count (0 when absent)
  std::string sampler_hint;           ///< [problem] sampler, when given (e.g. obstacle_based)
  std::vector<std::string> planners;  ///< [planner] keys, for reference

  /// Keys this reader does not use, as "file:line: unknown key 'section.key'".
  std::vector<std::string> warnings;
};

/// Parses INI text. @throws InputError "<name>:<line>: ..." for a line that is neither a
/// section, a comment, blank, nor key = value, and "<name>:<line>: key '<key>' repeats line
/// <first>" for a key given twice in a section other than [planner] (as OMPL.app, whose boost
/// config parser refuses a repeated option).
[[nodiscard]] std::vector<CfgEntry> parseCfg(const std::string& text, const std::string& name);

/// Reads a cfg and loads its meshes.
/// @throws InputError naming the file, key, line and value for a missing/unreadable file, a
///         binary file, a missing required key, a non-numeric/NaN/infinite value, a zero rotation
///         axis, volume min >= max, or a mesh error (see loadMesh).
[[nodiscard]] Problem loadProblem(const std::filesystem::path& cfg);

/// Builds the problem from already-parsed entries; `base_dir` resolves mesh paths.
[[nodiscard]] Problem problemFromCfg(const std::vector<CfgEntry>& entries,
                                     const std::string& cfg_name,
                                     const std::filesystem::path& base_dir);

/// Axis-angle (radians, axis not necessarily unit) to quaternion, as OMPL.app's
/// SO3StateSpace::StateType::setAxisAngle. @pre axis non-zero.
[[nodiscard]] Quat axisAngle(const Vec3& axis, double theta);

/// OMPL.app path files: one "x y z qx qy qz qw" line per state.
[[nodiscard]] std::vector<Pose> readPath(const std::filesystem::path& file);
/// Writes atomically (temporary name, then rename). Full double precision.
void writePath(const std::filesystem::path& file, const std::vector<Pose>& path);

}  // namespace voxprm
