#pragma once
// A plain description of what to show in 3D: the world, the robot and where it goes, and any
// number of named point and line sets (medial voxels coloured by clearance, samples, roadmap
// edges coloured by component). It knows nothing of the planner's classes, so every producer
// (`voxprm view`, `voxprm plan --html`, a test) fills it with plain vectors, and every exporter
// (PLY, glTF binary, the HTML viewer) reads only this.
//
// Frames: world-frame quantities are in the problem's units (as the meshes are); the robot mesh
// is in the robot's frame, placed in the world by a Pose (p_world = X.q * p_robot + X.p). No axis
// convention is imposed: exporters write coordinates unchanged.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "voxprm/core/types.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm {

struct Problem;

/// An 8-bit-per-channel sRGB colour.
struct Rgb8 {
  std::uint8_t r{0};
  std::uint8_t g{0};
  std::uint8_t b{0};
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

/// Dots in the world frame: medial voxel centres, samples, roadmap vertices.
/// Colour precedence: `colors` (one per point) if set, else `scalars` (one per point) mapped
/// through viridis over [min, max] of the scalars, else `color` for every point.
struct PointSet {
  std::string name{};             ///< shown in the viewer's toggles; unique within a scene
  std::vector<Vec3> positions{};  ///< world frame
  std::vector<double> scalars{};  ///< optional per-point value, e.g. clearance
  std::string scalar_name{};      ///< its legend label, e.g. "clearance (world units)"
  std::vector<Rgb8> colors{};     ///< optional per-point colour
  Rgb8 color{40, 90, 220};        ///< colour of every point when neither of the above is set
  double point_size_px{3.0};      ///< on-screen size in the HTML viewer
  bool visible{true};             ///< initial state of the viewer's toggle
};

/// Straight segments in the world frame: roadmap edges, a path polyline.
/// Colour precedence: `colors` (one per segment) if set, else `color`.
struct LineSet {
  std::string name{};                           ///< unique within a scene
  std::vector<std::array<Vec3, 2>> segments{};  ///< world frame
  std::vector<Rgb8> colors{};                   ///< optional per-segment colour
  Rgb8 color{90, 90, 90};
  bool visible{true};
};

/// Everything a scene export shows.
struct Scene {
  std::string title{};
  TriangleMesh world{};         ///< world frame
  TriangleMesh robot{};         ///< robot frame (placed by the poses below)
  std::vector<Pose> path{};     ///< the robot's path, in order (may be empty)
  std::optional<Pose> start{};  ///< drawn as a green robot
  std::optional<Pose> goal{};   ///< drawn as a red robot
  std::vector<PointSet> point_sets{};
  std::vector<LineSet> line_sets{};
};

/// Options shared by the file exporters.
struct ExportOptions {
  /// Copies of the robot placed along the path (equally spaced by SE(3) distance, first and
  /// last waypoint included). 0 exports no path copies.
  std::size_t robot_poses{10};
};

/// Checks the invariants the exporters rely on: triangle indices in range, colour/scalar
/// vectors empty or one per element, finite coordinates, unit quaternions (within 1e-6), unique
/// set names. A violation is a bug in the producer. @throws InternalError (VOXPRM_DEMAND).
void checkScene(const Scene& scene);

/// The world, robot, start, goal and title of a problem, with the given path.
[[nodiscard]] Scene sceneFromProblem(const Problem& problem, std::vector<Pose> path = {});

/// Normalised arc length of each waypoint: u[0] = 0, u[n-1] = 1, increments proportional to
/// OMPL's SE(3) distance (translation + acos|q1.q2|) between consecutive waypoints. A path of
/// zero length gets u[i] = i / (n - 1); a single waypoint gets {0}.
[[nodiscard]] std::vector<double> pathParameters(const std::vector<Pose>& path);

/// The pose at normalised arc length u in [0, 1] (clamped): lerp of the position and slerp of
/// the rotation between the two waypoints around u. @pre path not empty.
[[nodiscard]] Pose poseAlongPath(const std::vector<Pose>& path, const std::vector<double>& u,
                                 double at);

/// `count` poses equally spaced in normalised arc length (first and last waypoint included when
/// count >= 2; the first waypoint when count == 1). Empty when the path or count is empty.
[[nodiscard]] std::vector<Pose> posesAlongPath(const std::vector<Pose>& path, std::size_t count);

/// Colour of value t in [0, 1] (clamped; NaN maps to 0) on matplotlib's viridis map
/// (piecewise linear through 9 of its control points).
[[nodiscard]] Rgb8 viridis(double t);

/// A colour for category i (e.g. a roadmap component): 10 well-separated colours (Tableau 10),
/// then repeating.
[[nodiscard]] Rgb8 categoricalColor(std::size_t i);

/// One colour per point, resolved by the precedence documented on PointSet.
[[nodiscard]] std::vector<Rgb8> pointColors(const PointSet& set);
/// One colour per segment, resolved by the precedence documented on LineSet.
[[nodiscard]] std::vector<Rgb8> segmentColors(const LineSet& set);

/// Fixed colours of the exported objects (shared by all exporters so they look alike).
inline constexpr Rgb8 kWorldColor{170, 170, 178};
inline constexpr Rgb8 kRobotColor{240, 140, 30};
inline constexpr Rgb8 kStartColor{40, 180, 70};
inline constexpr Rgb8 kGoalColor{220, 50, 50};

}  // namespace voxprm
