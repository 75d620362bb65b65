#pragma once
// Rigid-body collision checking with FCL 0.7, with OMPL.app's semantics: robot and world are
// BVHModel<OBBRSS> triangle soups; a pose is valid when it satisfies the space's bounds and
// fcl::collide finds no contact (surfaces only: a robot wholly inside a closed obstacle is
// valid). Thread-safe: isValid may be called from several threads at once.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "voxprm/collision/check_counters.h"
#include "voxprm/collision/clearance_certifier.h"
#include "voxprm/core/se3.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm {

/// Why a pose is invalid.
enum class Validity { kValid, kOutOfBounds, kInContact };

/// "valid", "out of bounds" or "in contact" (for messages).
[[nodiscard]] const char* describe(Validity v);

/// The first invalid state of a motion a -> b, scanning the states i/n (i = 1..n) in order.
struct MotionFault {
  bool valid{true};      ///< no state of the motion is invalid
  unsigned segments{1};  ///< n, the motion's segment count at the scale used
  unsigned index{0};     ///< i of the first invalid state (0 when valid)
  double t{1.0};         ///< i / n, the fraction along the motion (1 when valid)
  Pose pose;             ///< the first invalid state (identity when valid)
  Validity reason{Validity::kValid};
};

class CollisionChecker {
 public:
  /// @param robot robot mesh in its frame (reference point at the origin)
  /// @param world environment mesh, world frame
  /// @param space the state space (bounds and motion resolution)
  CollisionChecker(const TriangleMesh& robot, const TriangleMesh& world, const Se3Space& space);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// In bounds and not in contact. Counts one state check, and one FCL call when in bounds
  /// (out-of-bounds poses never reach FCL).
  [[nodiscard]] bool isValid(const Pose& x) const;
  /// Like isValid, with the reason.
  [[nodiscard]] Validity classify(const Pose& x) const;
  /// The FCL contact test alone (no bounds check). Counts one FCL check.
  [[nodiscard]] bool inContact(const Pose& x) const;
  /// isValid's answer when the bounds or the certifier settle it without FCL; nullopt when only
  /// FCL can tell (then !inContact(x) is isValid's answer). Counts one state check either way,
  /// so that a caller which settles some poses cheaply and tests the rest with inContact counts
  /// what isValid would.
  [[nodiscard]] std::optional<bool> settle(const Pose& x) const;

  /// OMPL's DiscreteMotionValidator::checkMotion: `a` is assumed valid; `b` is checked first,
  /// then the interior states at i/n (n = space.validSegmentCount(a, b)) in bisection order,
  /// stopping at the first invalid one. `segment_scale` < 1 checks finer (0.1 = 10x finer; see
  /// segmentCount). With a certifier, a state the distance field certifies also proves its
  /// neighbours along the motion free as far as its margin carries (ClearanceCertifier::
  /// decide with a rate); those are skipped, and so is the stretch from `a` that a's own margin
  /// covers. The answer is still "all n states valid". Counts one motion check plus the state
  /// checks it makes, and the states it skipped (skippedStates).
  /// @pre segment_scale > 0 and finite (else InternalError)
  [[nodiscard]] bool checkMotion(const Pose& a, const Pose& b, double segment_scale = 1.0) const;
  /// checkMotion between two poses both known valid (roadmap vertices): `b` is not checked
  /// again (OMPL's validator checks it, at an FCL call when it is near a wall), only its
  /// certified reach is taken. Same answer as checkMotion whenever b is valid.
  [[nodiscard]] bool checkEdge(const Pose& a, const Pose& b) const;
  /// Whether the certifier proves the motion a -> b free whole without FCL (b in bounds, every
  /// reference point of the segment clear; `a` assumed valid as by checkMotion). Counts
  /// nothing; false without a certifier.
  [[nodiscard]] bool motionCertified(const Pose& a, const Pose& b) const {
    return certifier_ && space_.satisfiesBounds(b) && certifier_->certifiesMotion(a.p, b.p);
  }
  /// Like checkMotion, but returns the largest valid fraction t in [0,1] before the first
  /// invalid state in order along the segment (1 when the motion is valid), scanning in order.
  [[nodiscard]] double firstInvalidFraction(const Pose& a, const Pose& b,
                                            double segment_scale = 1.0) const;
  /// Scans the states i/n (i = 1..n, n = segmentCount(a, b, segment_scale)) in order along the
  /// motion and reports the first invalid one with its reason. `a` is not checked. Counts one
  /// motion check and one state check per state visited.
  [[nodiscard]] MotionFault firstInvalid(const Pose& a, const Pose& b,
                                         double segment_scale = 1.0) const;
  /// The motion's segment count: space().validSegmentCount(a, b) at scale 1, else
  /// max over components of ceil(d_i / (segment_scale * lvs_i)), at least 1.
  /// @pre segment_scale > 0 and finite
  [[nodiscard]] unsigned segmentCount(const Pose& a, const Pose& b,
                                      double segment_scale = 1.0) const;

  [[nodiscard]] const Se3Space& space() const { return space_; }
  /// Pose checks (isValid/classify/settle, including those inside motion checks), FCL calls and
  /// motion checks (checkMotion/firstInvalid) so far, summed over threads.
  [[nodiscard]] std::uint64_t stateChecks() const { return state_checks_.load(); }
  [[nodiscard]] std::uint64_t fclCalls() const { return fcl_calls_.load(); }
  [[nodiscard]] std::uint64_t motionChecks() const { return motion_checks_.load(); }
  /// States found valid by the certifier without FCL, and motions certified whole.
  [[nodiscard]] std::uint64_t certifiedStates() const { return certified_states_.load(); }
  [[nodiscard]] std::uint64_t certifiedMotions() const { return certified_motions_.load(); }
  /// States the certifier's triangle verdicts settled without an FCL call (free or in contact;
  /// see ClearanceCertifier::decide).
  [[nodiscard]] std::uint64_t triangleChecks() const { return triangle_checks_.load(); }
  /// Interior states of motions that checkMotion did not check because a certified neighbour's
  /// margin covers them.
  [[nodiscard]] std::uint64_t skippedStates() const { return skipped_states_.load(); }
  /// Every counter at once (each read atomically; checks running meanwhile may land in some
  /// fields and not yet in others).
  [[nodiscard]] CheckCounters counters() const {
    return {state_checks_.load(),     fcl_calls_.load(),         motion_checks_.load(),
            certified_states_.load(), certified_motions_.load(), triangle_checks_.load(),
            skipped_states_.load()};
  }
  /// Sets the counters to 0 (not meant to race with checks in other threads).
  void resetCounters();

  /// Distance between the posed robot and the world (FCL distance; 0 or less in contact), as
  /// OMPL.app's FCLStateValidityChecker::clearance. Counts one FCL call.
  [[nodiscard]] double clearance(const Pose& x) const;

  /// Lets isValid and checkMotion skip FCL where the voxel distance field proves a pose or a
  /// whole motion collision-free, or its triangle verdicts settle a pose near a wall (see
  /// clearance_certifier.h). Answers do not change: a certified pose is one FCL would accept,
  /// and a triangle verdict is FCL's. Set before planning; not thread-safe against checks.
  void setCertifier(std::shared_ptr<const ClearanceCertifier> certifier) {
    certifier_ = std::move(certifier);
  }
  [[nodiscard]] const ClearanceCertifier* certifier() const { return certifier_.get(); }
  /// surfaceRmsRadius of the robot mesh (geometry/robot_radii.h): how far its surface moves in
  /// root mean square per radian turned, over sqrt(2/3).
  [[nodiscard]] double robotRmsRadius() const { return robot_rms_radius_; }

 private:
  /// A motion's rate per unit fraction: metres moved and radians turned (rotation angle).
  struct Rate {
    double speed, turn;
  };
  /// classify(), and for a state on a motion at `rate` (null: a lone pose) the reach of its
  /// proof as ClearanceCertifier::decide gives it (0 unless certified).
  Validity classifyAt(const Pose& x, const Rate* rate, double& reach) const;
  /// classifyAt without the state count and the FCL call: nullopt when FCL must decide.
  std::optional<Validity> settleAt(const Pose& x, const Rate* rate, double& reach) const;
  /// The interior states a reach covers on each side of its state, of a motion of n segments.
  static unsigned stepsWithin(double reach, unsigned n);
  bool motion(const Pose& a, const Pose& b, double segment_scale, bool b_valid) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::shared_ptr<const ClearanceCertifier> certifier_;
  mutable std::atomic<std::uint64_t> certified_states_{0};
  mutable std::atomic<std::uint64_t> certified_motions_{0};
  mutable std::atomic<std::uint64_t> triangle_checks_{0};
  mutable std::atomic<std::uint64_t> skipped_states_{0};
  Se3Space space_;
  double robot_rms_radius_{0.0};
  mutable std::atomic<std::uint64_t> state_checks_{0};
  mutable std::atomic<std::uint64_t> fcl_calls_{0};
  mutable std::atomic<std::uint64_t> motion_checks_{0};
};

}  // namespace voxprm
