#pragma once
// A small collision checker for tests of the checker contract and of code written against the
// interfaces: a ball robot of radius r among solid axis-aligned boxes, exact in closed form.
// It shares the motion algorithm (DiscreteChecker) with the real checkers, but its pose test
// is a few lines that a test can trust by reading: the ball touches a box when the distance
// from its centre to the box is at most r (orientation does not matter).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "voxprm/collision/collision_checker.h"

namespace voxprm::testing {

class FakeBallChecker final : public DiscreteChecker {
 public:
  FakeBallChecker(double radius, std::vector<Aabb> boxes, const Se3Space& space)
      : radius_(radius), boxes_(std::move(boxes)), space_(space) {}

  [[nodiscard]] const Se3Space& space() const override { return space_; }
  [[nodiscard]] bool inContact(const Pose& x) const override {
    counts_.add(Count::kFclCalls);
    return distance(x.p) <= radius_;
  }
  [[nodiscard]] double clearance(const Pose& x) const override {
    counts_.add(Count::kFclCalls);
    return distance(x.p) - radius_;
  }
  [[nodiscard]] double robotRmsRadius() const override { return 0.0; }
  [[nodiscard]] CheckCounters counters() const override { return counts_.snapshot(); }
  [[nodiscard]] bool motionCertified(const Pose&, const Pose&) const override { return false; }

  /// Distance from p to the nearest box (0 inside one; +inf without boxes).
  [[nodiscard]] double distance(const Vec3& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Aabb& b : boxes_) d = std::min(d, (p - p.cwiseMax(b.min).cwiseMin(b.max)).norm());
    return d;
  }
  /// The pose test by hand, counting nothing: in bounds and clear of every box.
  [[nodiscard]] bool validByHand(const Pose& x) const {
    return space_.satisfiesBounds(x) && distance(x.p) > radius_;
  }

 private:
  std::optional<Validity> verdictAt(const Pose& x, const Rate*, double& reach) const override {
    reach = 0;
    if (!space_.satisfiesBounds(x)) return Validity::kOutOfBounds;
    return std::nullopt;
  }
  bool contactAt(const Pose& x) const override { return inContact(x); }
  double validReach(const Pose&, const Rate&) const override { return 0.0; }
  bool hasProofs() const override { return false; }

  double radius_;
  std::vector<Aabb> boxes_;
  Se3Space space_;
};

}  // namespace voxprm::testing
