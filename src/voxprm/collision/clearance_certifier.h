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
// minimum with that distance unless the whole world lies inside the grid.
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
// Cost: one lookup per state by R, at most kSphereBudget by the tree (0.56-0.71 us a pose on
// average on Easy, cubicles and Twistycool, measured); O(2^depth) lookups per motion in the worst
// case (usually 1-3).
#include <memory>

#include "voxprm/core/types.h"
#include "voxprm/geometry/sphere_tree.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {

class ClearanceCertifier {
 public:
  /// Distance-field lookups one pose may spend in the robot's sphere tree before it is left to
  /// FCL: at the 0.05-0.08 us measured for R's one-lookup test, 13-20 us, about an FCL call.
  static constexpr int kSphereBudget = 256;

  /// @param map distance field over (a box containing) the space's bounds; shared, read-only
  /// @param robot_radius_m circumscribed radius R of the robot about its reference point
  /// @param world_bounds bounding box of the world mesh (to know whether all of it is gridded)
  /// @param spheres sphere tree of the robot in its frame (optional: empty certifies by R only)
  ClearanceCertifier(std::shared_ptr<const VoxelMap> map, double robot_radius_m,
                     const Aabb& world_bounds, SphereTree spheres = {});

  /// A lower bound on the distance from p_world to the world's surface (may be negative).
  [[nodiscard]] double clearanceLowerBound(const Vec3& p_world) const;
  /// True when a robot with its reference point at p_world cannot touch the world.
  [[nodiscard]] bool certifiesState(const Vec3& p_world) const {
    return clearanceLowerBound(p_world) > robot_radius_;
  }
  /// True when the robot at pose x cannot touch the world: by R (certifiesState), else by the
  /// robot's sphere tree.
  [[nodiscard]] bool certifiesPose(const Pose& x) const {
    return certifiesState(x.p) || spheresClear(x);
  }
  /// True when every pose on the straight motion a -> b (any rotation) is collision-free.
  [[nodiscard]] bool certifiesMotion(const Vec3& a_world, const Vec3& b_world) const;

  [[nodiscard]] double robotRadius() const { return robot_radius_; }
  [[nodiscard]] const VoxelMap& map() const { return *map_; }
  [[nodiscard]] std::shared_ptr<const VoxelMap> sharedMap() const { return map_; }

 private:
  bool spheresClear(const Pose& x) const;
  bool certifySegment(const Vec3& a, double la, const Vec3& b, double lb, int depth) const;
  std::shared_ptr<const VoxelMap> map_;
  double robot_radius_;
  double half_diagonal_;
  bool world_inside_grid_;
  Aabb grid_box_;
  SphereTree spheres_;
};

}  // namespace voxprm
