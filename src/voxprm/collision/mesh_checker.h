#pragma once
// Rigid-body collision checking with FCL 0.7, with OMPL.app's semantics: robot and world are
// BVHModel<OBBRSS> triangle soups; a pose is valid when it satisfies the space's bounds and
// fcl::collide finds no contact (surfaces only: a robot wholly inside a closed obstacle is
// valid). Motions as OMPL 1.5's DiscreteMotionValidator (DiscreteChecker). Thread-safe.
#include <memory>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm {

class MeshChecker final : public DiscreteChecker {
 public:
  /// @param robot robot mesh in its frame (reference point at the origin)
  /// @param world environment mesh, world frame
  /// @param space the state space (bounds and motion resolution)
  /// @pre both meshes have triangles (else InternalError)
  MeshChecker(const TriangleMesh& robot, const TriangleMesh& world, const Se3Space& space);
  ~MeshChecker() override;
  MeshChecker(const MeshChecker&) = delete;
  MeshChecker& operator=(const MeshChecker&) = delete;

  [[nodiscard]] const Se3Space& space() const override { return space_; }
  /// The FCL contact test alone (no bounds check). Counts one FCL call.
  [[nodiscard]] bool inContact(const Pose& x) const override;
  /// FCL's distance. Counts one FCL call.
  [[nodiscard]] double clearance(const Pose& x) const override;
  [[nodiscard]] double robotRmsRadius() const override { return robot_rms_radius_; }
  [[nodiscard]] CheckCounters counters() const override { return counts_.snapshot(); }
  /// FCL proves nothing along a motion.
  [[nodiscard]] bool motionCertified(const Pose&, const Pose&) const override { return false; }

 private:
  std::optional<Validity> verdictAt(const Pose& x, const Rate* rate, double& reach) const override;
  bool contactAt(const Pose& x) const override { return inContact(x); }
  double validReach(const Pose&, const Rate&) const override { return 0.0; }
  bool hasProofs() const override { return false; }

  struct Impl;
  std::unique_ptr<Impl> impl_;
  Se3Space space_;
  double robot_rms_radius_{0.0};
};

}  // namespace voxprm
