#pragma once
// Certified-free states and motions from a voxel distance field, without FCL calls.
//
// Let D(p) be the true distance from a world point p to the obstacle surface. D is 1-Lipschitz.
// The voxel map stores f(c), the distance between the centre c of p's voxel and the centre of
// the nearest occupied voxel (occupied = touched by a triangle, so a free voxel holds no
// surface). The surface point s nearest to c lies in an occupied voxel whose centre is within
// h sqrt(3)/2 of s, hence D(c) >= f(c) - h sqrt(3)/2 and
//     D(p) >= L(p) := f(c) - h sqrt(3)/2 - |p - c|.
// Obstacles outside the grid are farther than p's distance to the grid's box, so L also takes the
// minimum with that distance unless the whole world lies inside the grid. Only the world the
// robot can reach matters: with the box its reference point stays in (the space's bounds), every
// robot point lies within R of it, so "the whole world" may be read as the world's part within
// that box grown by R; poses whose reference point leaves the box are then never certified.
// When the world lies inside the grid, a point p outside it is at least |p - q| from the world,
// q the nearest point of the grid's box, and D(p) >= D(q) - |p - q| (1-Lipschitz), so
// L(p) = max(|p - q|, L(q) - |p - q|): a robot that sticks out of the grid can still be
// certified (the FCL calls it saves are cheap ones, the robot clear of the world:
// docs/benchmarks.md, "Certifier reach and valid edge ends").
// Every point of the robot is within its circumscribed radius R of the reference point, so a
// pose whose reference point has L(p) > R is collision-free whatever its orientation.
// A straight motion from a to b (length l) keeps min D >= (D(a) + D(b) - l) / 2 >= (L(a) + L(b)
// - l) / 2 along the whole segment, whatever the rotation does; when that bound is not above R
// the segment is bisected (L at the midpoint is one lookup) up to a depth limit.
// Robot spheres: with a sphere tree of the robot (geometry/sphere_tree.h), a pose is also
// certified when some cut of the tree has every sphere's posed centre c with L(c) > its radius:
// each sphere then holds no world surface, and every robot triangle lies in one of them. The
// tree is descended from the root, children with the smaller margin first, and stops at the
// first leaf that is not clear. This certifies poses much closer to obstacles than R does (an
// elongated robot's R is far larger than its parts). A pose gives up (is left to FCL) after
// kSphereBudget lookups: a robot of thousands of leaves near a wall would otherwise cost more
// than the FCL call it saves.
// Triangle verdicts (decide(), with ContactTriangles): a pose the spheres do not certify is
// settled without an FCL traversal when few triangles are near. The world's triangles are binned
// on a coarse grid (cells of the robot's bounding radius); those binned in the cells the posed
// robot's bounding sphere covers (cells of the robot's bounding radius: 1-3 an axis), and whose
// boxes meet that sphere, are paired with every robot triangle; pairs whose bounding sphere and
// box are apart, or of which one triangle lies wholly on one side of the other's plane, are
// dropped, and the rest go to FCL's own triangle test (fcl::detail::Intersect::
// intersect_Triangle) with the relative transform FCL computes: the test fcl::collide applies to
// the pairs its BVH traversal reaches. (Its first two separating axes are the two normals, so the
// plane culls only spare calls that would fail at once.) Why the verdict equals FCL's: if FCL
// finds robot triangle i touching world triangle j at a point P, P is in the robot's bounding
// sphere, in a cell of its box where j is binned, in i's bounding sphere, j's box and both
// triangles' planes, so the pair is tested, with the same numbers. Conversely a pair found
// touching is one FCL reaches unless its bounding volumes round apart. (FCL's triangle test itself
// can report a hit at a gap for an exactly collinear triangle in the other's plane; the mesh loader
// drops zero-area triangles.) Bins are widened by kTriangleSlack of a bin cell and bounds by
// kTriangleSlack of a voxel, far above rounding (and above GridGeometry's 1e-9-cell tolerance
// at the grid's max face). A pose is left to FCL when its cells list more than
// kMaxScanned entries, more than kMaxNearTriangles world triangles are near, more than
// kPairBudget pairs need their bounds compared (robot triangles whose sphere meets the near
// triangles' box, times their count), or more than kTriangleBudget pairs are left after the
// bounds; so are robots of more than kMaxRobotTriangles triangles.
// Cost: one lookup per state by R, at most kSphereBudget by the tree; a triangle verdict at most
// kTriangleBudget triangle tests after the bounds of at most kPairBudget pairs, below an FCL call
// on the problems it serves (docs/benchmarks.md, "Robot sphere trees" and "Triangle verdicts");
// O(2^depth) lookups per motion in the worst case (usually 1-3).
#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "voxprm/core/types.h"
#include "voxprm/geometry/mesh.h"
#include "voxprm/geometry/sphere_tree.h"
#include "voxprm/voxel/voxel_field.h"
#include "voxprm/voxel/voxelize.h"

namespace voxprm {

class VoxelMap;

/// The robot's and the world's triangles as the collision checker's FCL models hold them (one
/// soup each, corners in mesh order), with bounding spheres (robot, in its frame), boxes and
/// planes (world), and the world's triangles binned on a coarse grid of their own.
struct ContactTriangles {
  explicit ContactTriangles(GridGeometry bins_grid) : grid(std::move(bins_grid)) {}
  struct Sphere {
    Vec3 centre;
    double radius;
  };
  std::vector<std::array<Vec3, 3>> robot;
  std::vector<Sphere> robot_spheres;
  std::vector<Vec3> robot_normals;        ///< unit, or zero for a degenerate triangle (robot frame)
  Sphere robot_bound{Vec3::Zero(), 0.0};  ///< holds every robot vertex (robot frame)
  std::vector<std::array<Vec3, 3>> world;
  std::vector<Aabb> world_boxes;
  struct Plane {
    Vec3 normal;    ///< unit, or zero for a degenerate triangle
    double offset;  ///< normal . corner
  };
  std::vector<Plane> world_planes;
  GridGeometry grid;  ///< of the bins: covers the world's box
  TriangleBins bins;
};

/// ContactTriangles of `robot` and `world`; null when either is empty or the robot has more
/// than ClearanceCertifier::kMaxRobotTriangles triangles.
/// @throws InputError when the bins would exceed `memory_limit_bytes`.
[[nodiscard]] std::shared_ptr<const ContactTriangles> makeContactTriangles(
    const TriangleMesh& robot, const TriangleMesh& world, unsigned threads,
    std::uint64_t memory_limit_bytes);

/// How ClearanceCertifier::decide settled a pose.
enum class PoseVerdict {
  kCertified,         ///< free by the distance field (R or the sphere tree)
  kTrianglesFree,     ///< free by the triangle tests near the robot
  kTrianglesContact,  ///< in contact: a robot and a world triangle touch
  kUnknown,           ///< left to FCL
};

class ClearanceCertifier {
 public:
  /// Distance-field lookups one pose may spend in the robot's sphere tree before it is left to
  /// FCL: about the cost of one FCL call (docs/benchmarks.md, "Robot sphere trees").
  static constexpr int kSphereBudget = 256;
  /// Triangle verdicts' limits (see the file comment); beyond them a pose goes to FCL.
  static constexpr int kMaxRobotTriangles = 1024;
  static constexpr int kMaxNearTriangles = 64;
  static constexpr int kMaxScanned = 256;
  static constexpr int kPairBudget = 2048;
  static constexpr int kTriangleBudget = 256;
  /// Bins and bounds are widened by this many voxels against rounding.
  static constexpr double kTriangleSlack = 1e-6;

  /// @param map distance field over (a box containing) the space's bounds; shared, read-only
  /// @param robot_radius_m circumscribed radius R of the robot about its reference point
  /// @param world_bounds bounding box of the world mesh (to know whether all of it is gridded)
  /// @param spheres sphere tree of the robot in its frame (optional: empty certifies by R only)
  /// @param triangles optional: triangle verdicts in decide()
  /// @param pose_bounds optional: the box the robot's reference point stays in (the space's
  /// bounds). Given, the grid need only hold the world's part within R of it (see the file
  /// comment), and poses outside it are never certified. Empty: poses anywhere.
  ClearanceCertifier(std::shared_ptr<const VoxelField> map, double robot_radius_m,
                     const Aabb& world_bounds, SphereTree spheres = {},
                     std::shared_ptr<const ContactTriangles> triangles = nullptr,
                     const Aabb& pose_bounds = {});

  /// The part of `world_bounds` a robot of circumscribed radius `robot_radius_m` can reach with
  /// its reference point in `pose_bounds` (their intersection after growing pose_bounds by the
  /// radius; empty when they are apart).
  [[nodiscard]] static Aabb reachableWorld(const Aabb& world_bounds, const Aabb& pose_bounds,
                                           double robot_radius_m);

  /// A lower bound on the distance from p_world to the world's surface (may be negative); with
  /// pose_bounds, to the part of it the robot can reach.
  [[nodiscard]] double clearanceLowerBound(const Vec3& p_world) const;
  /// True when a robot with its reference point at p_world cannot touch the world.
  [[nodiscard]] bool certifiesState(const Vec3& p_world) const {
    return posable(p_world) && clearanceLowerBound(p_world) > robot_radius_;
  }
  /// True when the grid holds every world surface point the robot can reach (so that no
  /// distance to the grid's faces bounds the clearance).
  [[nodiscard]] bool worldInsideGrid() const { return world_inside_grid_; }
  /// True when the robot at pose x cannot touch the world: by R (certifiesState), else by the
  /// robot's sphere tree.
  [[nodiscard]] bool certifiesPose(const Pose& x) const {
    return certifiesState(x.p) || spheresClear(x);
  }
  /// certifiesPose, then (with ContactTriangles) the triangle verdicts: the same answer as
  /// FCL's fcl::collide whenever it is not kUnknown.
  [[nodiscard]] PoseVerdict decide(const Pose& x) const;
  /// decide() for a pose on a motion whose position moves `speed` metres and whose rotation
  /// turns `turn` radians (rotation angle, not the quaternion half-angle) per unit of the
  /// motion's fraction. On kCertified, `reach` is set to the fraction s > 0 the proof carries:
  /// every pose within s * speed of x.p and s * turn of x.q is free too; else to 0. Why: a
  /// robot point at distance rho from the reference moves at most s (speed + turn rho), and the
  /// distance bound L is 1-Lipschitz, so a clear sphere (margin m = L(c) - radius) stays clear
  /// while that is below m. By R the turn does not matter (any orientation is free).
  [[nodiscard]] PoseVerdict decide(const Pose& x, double speed, double turn, double& reach) const;
  /// The reach decide() gives when x is certified (>= 0), without triangle verdicts; -1 when x
  /// is not certified.
  [[nodiscard]] double certifiedReach(const Pose& x, double speed, double turn) const;
  /// True when every pose on the straight motion a -> b (any rotation) is collision-free.
  [[nodiscard]] bool certifiesMotion(const Vec3& a_world, const Vec3& b_world) const;

  [[nodiscard]] double robotRadius() const { return robot_radius_; }
  [[nodiscard]] const VoxelField& map() const { return *map_; }
  [[nodiscard]] std::shared_ptr<const VoxelField> sharedMap() const { return map_; }

 private:
  /// With `reach`, also the smallest margin / (speed + turn |centre|) over the clear cut.
  bool spheresClear(const Pose& x, double speed = 0, double turn = 0,
                    double* reach = nullptr) const;
  /// The fraction a clear margin carries at `rate` metres per unit fraction (slightly less).
  double reachOf(double margin, double rate) const;
  PoseVerdict trianglesDecide(const Pose& x) const;
  bool certifySegment(const Vec3& a, double la, const Vec3& b, double lb, int depth) const;
  /// L(p) for a point p in voxel ijk (linear index id) of the grid.
  double boundInGrid(const Vec3& p, const Vec3i& ijk, std::size_t id) const;
  /// False when the grid holds only the world's reachable part and p is outside pose_bounds.
  [[nodiscard]] bool posable(const Vec3& p) const { return !clipped_ || pose_bounds_.contains(p); }
  std::shared_ptr<const VoxelField> map_;
  const VoxelMap* dense_;  ///< map_ when it is the dense VoxelMap (read directly), else null
  GridGeometry grid_;      ///< map_'s grid, which does not change while the certificate lives
  double robot_radius_;
  double half_diagonal_;
  bool world_inside_grid_;
  bool clipped_{false};  ///< world_inside_grid_ holds only for the reachable part
  Aabb pose_bounds_;
  Aabb grid_box_;
  SphereTree spheres_;
  std::shared_ptr<const ContactTriangles> triangles_;
};

}  // namespace voxprm
