#pragma once
// The SE(3) state space as OMPL's SE3StateSpace defines it: R^3 (weight 1) x SO(3) (weight 1).
// It lives in core, not in planning, because the collision layer's motion validator needs its
// interpolation and segment count, and layers only look down.
//
// Distances follow OMPL 1.5: R^3 is Euclidean; SO(3) is the angle between the quaternions on S^3,
// acos(|q1.q2|), in [0, pi/2] (half the rotation angle), so q and -q are at distance 0.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "voxprm/core/types.h"

namespace voxprm {

/// acos(|q1 . q2|): OMPL's SO3StateSpace::distance. In [0, pi/2].
[[nodiscard]] inline double rotationDistance(const Quat& a, const Quat& b) {
  const double d = std::abs(a.coeffs().dot(b.coeffs()));
  return d > 1.0 - 1e-9 ? 0.0 : std::acos(d);
}

/// Spherical interpolation along the shorter arc, as OMPL's SO3StateSpace::interpolate.
[[nodiscard]] Quat slerp(const Quat& from, const Quat& to, double t);

struct Se3Weights {
  double translation{1.0};
  double rotation{1.0};
};

/// The SE(3) space over position bounds, with OMPL's metric and motion resolution.
class Se3Space {
 public:
  /// @param bounds position bounds (a state outside them is invalid)
  /// @param longest_valid_segment_fraction OMPL's default 0.01 of each component's extent
  explicit Se3Space(const Aabb& bounds, Se3Weights weights = {},
                    double longest_valid_segment_fraction = 0.01);

  [[nodiscard]] const Aabb& bounds() const { return bounds_; }
  [[nodiscard]] const Se3Weights& weights() const { return weights_; }
  /// Weighted sum of translation and rotation distance (OMPL's CompoundStateSpace::distance):
  /// translationTerm + rotationTerm, each >= 0.
  [[nodiscard]] double distance(const Pose& a, const Pose& b) const {
    return translationTerm(a, b) + rotationTerm(a, b);
  }
  [[nodiscard]] double translationTerm(const Pose& a, const Pose& b) const {
    return weights_.translation * (a.p - b.p).norm();
  }
  [[nodiscard]] double rotationTerm(const Pose& a, const Pose& b) const {
    return weights_.rotation * rotationDistance(a.q, b.q);
  }
  /// Lerp of the position, slerp of the rotation; t in [0, 1].
  [[nodiscard]] Pose interpolate(const Pose& a, const Pose& b, double t) const;
  /// OMPL's validSegmentCount: max over components of ceil(d_i / lvs_i), at least 1.
  [[nodiscard]] unsigned validSegmentCount(const Pose& a, const Pose& b) const;
  /// Position inside the bounds (with OMPL's epsilon tolerance) and a unit quaternion.
  [[nodiscard]] bool satisfiesBounds(const Pose& x) const;
  /// Longest valid segment of the translation (fraction x bounds diagonal) and rotation
  /// (fraction x pi/2) components.
  [[nodiscard]] double translationSegment() const { return lvs_translation_; }
  [[nodiscard]] double rotationSegment() const { return lvs_rotation_; }
  [[nodiscard]] double segmentFraction() const { return fraction_; }
  /// The largest possible distance: weighted bounds diagonal + weighted pi/2.
  [[nodiscard]] double maxExtent() const;

 private:
  Aabb bounds_;
  Se3Weights weights_;
  double fraction_;
  double lvs_translation_;
  double lvs_rotation_;
};

}  // namespace voxprm
