#pragma once
// Rigid-body collision checking with FCL 0.7, with OMPL.app's semantics: robot and world are
// BVHModel<OBBRSS> triangle soups; a pose is valid when it satisfies the space's bounds and
// fcl::collide finds no contact (surfaces only: a robot wholly inside a closed obstacle is
// valid). Thread-safe: isValid may be called from several threads at once.
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "voxprm/core/se3.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm {

/// Why a pose is invalid.
enum class Validity { kValid, kOutOfBounds, kInContact };

class CollisionChecker {
 public:
  /// @param robot robot mesh in its frame (reference point at the origin)
  /// @param world environment mesh, world frame
  /// @param space the state space (bounds and motion resolution)
  CollisionChecker(const TriangleMesh& robot, const TriangleMesh& world, const Se3Space& space);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// In bounds and not in contact. Counts one check.
  [[nodiscard]] bool isValid(const Pose& x) const;
  /// Like isValid, with the reason.
  [[nodiscard]] Validity classify(const Pose& x) const;
  /// The FCL contact test alone (no bounds check). Counts one FCL check.
  [[nodiscard]] bool inContact(const Pose& x) const;

  /// OMPL's DiscreteMotionValidator::checkMotion: `a` is assumed valid; `b` is checked first,
  /// then the interior states at i/n (n = space.validSegmentCount(a, b)) in bisection order,
  /// stopping at the first invalid one. `segment_scale` < 1 checks finer (0.1 = 10x finer).
  [[nodiscard]] bool checkMotion(const Pose& a, const Pose& b, double segment_scale = 1.0) const;
  /// Like checkMotion, but returns the largest valid fraction t in [0,1] before the first
  /// invalid state in order along the segment (1 when the motion is valid), scanning in order.
  [[nodiscard]] double firstInvalidFraction(const Pose& a, const Pose& b,
                                            double segment_scale = 1.0) const;

  [[nodiscard]] const Se3Space& space() const { return space_; }
  /// Pose checks (isValid/classify) and FCL calls so far.
  [[nodiscard]] std::uint64_t stateChecks() const { return state_checks_.load(); }
  [[nodiscard]] std::uint64_t fclCalls() const { return fcl_calls_.load(); }
  [[nodiscard]] std::uint64_t motionChecks() const { return motion_checks_.load(); }
  void resetCounters();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Se3Space space_;
  mutable std::atomic<std::uint64_t> state_checks_{0};
  mutable std::atomic<std::uint64_t> fcl_calls_{0};
  mutable std::atomic<std::uint64_t> motion_checks_{0};
};

}  // namespace voxprm
