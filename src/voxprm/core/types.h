#pragma once
// Math types shared by every layer. World-space quantities are in metres (or the mesh's
// units); index-space quantities (voxel coordinates) use the integer types.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace voxprm {

using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Vec3i = Eigen::Vector3i;
using Quat = Eigen::Quaterniond;

/// Axis-aligned box in world space. Empty when any min > max.
struct Aabb {
  Vec3 min{Vec3::Constant(std::numeric_limits<double>::infinity())};
  Vec3 max{Vec3::Constant(-std::numeric_limits<double>::infinity())};

  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  [[nodiscard]] Vec3 extent() const { return max - min; }
  [[nodiscard]] Vec3 center() const { return 0.5 * (min + max); }
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  /// True when `box` lies wholly inside (an empty box is inside any box).
  [[nodiscard]] bool contains(const Aabb& box) const {
    return box.empty() || (contains(box.min) && contains(box.max));
  }
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

/// A rigid-body pose: the position of the robot's reference point and a unit quaternion.
/// Written X_world_robot in frame notation: p_world = X.q * p_robot + X.p.
struct Pose {
  Vec3 p{Vec3::Zero()};
  Quat q{Quat::Identity()};

  [[nodiscard]] Vec3 apply(const Vec3& p_robot) const { return q * p_robot + p; }
};

}  // namespace voxprm
